// The InputError a reader throws, captured so that a test can check its file,
// place and message separately.
#pragma once

#include <optional>
#include <utility>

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
