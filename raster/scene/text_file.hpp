// Reading a whole input file (scene or OBJ) into memory, so that the parsers
// work on one string and report errors by line.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

#include "raster/error.hpp"

namespace raster::scene {

// Throws InputError(file, "open", "cannot read file: <reason>").
inline std::string read_text_file(const std::filesystem::path& file) {
    const auto fail = [&](int error) {
        return InputError(file.string(), "open", std::string("cannot read file: ") + std::strerror(error));
    };
    errno = 0;
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> stream(std::fopen(file.c_str(), "rb"), &std::fclose);
    if (!stream) throw fail(errno);
    std::string text;
    char buffer[1 << 16];
    while (const std::size_t count = std::fread(buffer, 1, sizeof buffer, stream.get())) {
        text.append(buffer, count);
    }
    // fopen succeeds on a directory on Linux; the read then fails with EISDIR.
    if (std::ferror(stream.get())) throw fail(errno != 0 ? errno : EIO);
    return text;
}

}  // namespace raster::scene
