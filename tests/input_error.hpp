// The InputError a reader throws, captured so that a test can check its file,
// place and message separately.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include <doctest/doctest.h>

#include "raster/error.hpp"

template <class Read>
std::optional<raster::InputError> input_error(Read&& read) {
    try {
        std::forward<Read>(read)();
    } catch (const raster::InputError& e) {
        return e;
    }
    return std::nullopt;
}

// Checks that `read` throws an InputError of `file`, at a place starting with
// `place`, whose message contains `expected`.
template <class Read>
void check_input_error(Read&& read, const std::string& file, const std::string& place, const std::string& expected) {
    const auto error = input_error(std::forward<Read>(read));
    REQUIRE_MESSAGE(error.has_value(), "no InputError; expected one at " << place);
    CHECK(error->file() == file);
    CHECK_MESSAGE(error->place().rfind(place, 0) == 0, std::string(error->what()));
    CHECK_MESSAGE(error->message().find(expected) != std::string::npos, std::string(error->what()));
}
