// Reading a whole input file (scene or OBJ) into memory, so that the parsers
// work on one string and report errors by line.
#pragma once

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

#include <sys/stat.h>

#include "raster/error.hpp"

namespace raster::scene {

// Throws InputError(file, "open", "cannot read file: <reason>"), or
// InputError(file, "open", "expected a file of at most N bytes, ...") past
// `max_bytes`: checked before reading for a regular file and while reading for
// anything else (a device such as /dev/zero or a pipe never ends by itself),
// so a hostile path costs at most `max_bytes` of memory.
inline std::string read_text_file(const std::filesystem::path& file, std::uintmax_t max_bytes) {
    const auto fail = [&](int error) {
        return InputError(file.string(), "open", std::string("cannot read file: ") + std::strerror(error));
    };
    const auto too_large = [&](const std::string& size) {
        return InputError(file.string(), "open",
                          "expected a file of at most " + std::to_string(max_bytes) + " bytes, got " + size);
    };
    errno = 0;
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> stream(std::fopen(file.c_str(), "rb"), &std::fclose);
    if (!stream) throw fail(errno);
    struct stat status {};
    if (::fstat(::fileno(stream.get()), &status) == 0 && S_ISREG(status.st_mode)) {
        if (std::uintmax_t(status.st_size) > max_bytes) throw too_large(std::to_string(status.st_size) + " bytes");
    }
    std::string text;
    char buffer[1 << 16];
    while (const std::size_t count = std::fread(buffer, 1, sizeof buffer, stream.get())) {
        if (text.size() + count > max_bytes) throw too_large("more");
        text.append(buffer, count);
    }
    // fopen succeeds on a directory on Linux; the read then fails with EISDIR.
    if (std::ferror(stream.get())) throw fail(errno != 0 ? errno : EIO);
    return text;
}

}  // namespace raster::scene
