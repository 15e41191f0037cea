// Reading a whole input file (scene or OBJ) into memory, so that the parsers
// work on one string and report errors by line.
#pragma once

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

#include <string_view>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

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
    std::uintmax_t expected = 0;  // the size fstat gives a regular file
    struct stat status {};
    if (::fstat(::fileno(stream.get()), &status) == 0 && S_ISREG(status.st_mode)) {
        if (std::uintmax_t(status.st_size) > max_bytes) throw too_large(std::to_string(status.st_size) + " bytes");
        expected = std::uintmax_t(status.st_size);
    }
    // Read straight into the string, sized once for a regular file (one byte
    // more, to see the end): no bounce buffer and no regrowth, whose copies
    // touch fresh pages, each a page fault, costly on virtual machines.
    std::string text;
    std::size_t length = 0;
    for (;;) {
        if (length == text.size()) {
            if (length > max_bytes) throw too_large("more");
            text.resize(
                std::size_t(std::min(max_bytes + 1, std::max(expected + 1, 2 * std::uintmax_t(length) + 4096))));
        }
        const std::size_t count = std::fread(text.data() + length, 1, text.size() - length, stream.get());
        if (count == 0) break;
        length += count;
    }
    text.resize(length);
    // fopen succeeds on a directory on Linux; the read then fails with EISDIR.
    if (std::ferror(stream.get())) throw fail(errno != 0 ? errno : EIO);
    return text;
}

// A whole binary input file (GLB, binary PLY or STL): a regular file
// mapped, so that its bytes are neither zeroed nor copied into fresh pages
// (what read_text_file's read costs, docs/view.md); anything else, and every
// refusal, as read_text_file reads and words it.
class FileBytes {
public:
    FileBytes(const std::filesystem::path& file, std::uintmax_t max_bytes) {
        const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd >= 0) {
            struct stat status {};
            if (::fstat(fd, &status) == 0 && S_ISREG(status.st_mode) && status.st_size > 0 &&
                std::uintmax_t(status.st_size) <= max_bytes) {
                void* map = ::mmap(nullptr, std::size_t(status.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
                if (map != MAP_FAILED) {
                    map_ = map;
                    size_ = std::size_t(status.st_size);
                }
            }
            ::close(fd);
        }
        if (map_ == nullptr) text_ = read_text_file(file, max_bytes);
    }
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;
    ~FileBytes() {
        if (map_ != nullptr) ::munmap(map_, size_);
    }

    std::string_view bytes() const {
        return map_ != nullptr ? std::string_view(static_cast<const char*>(map_), size_) : std::string_view(text_);
    }

private:
    void* map_ = nullptr;
    std::size_t size_ = 0;
    std::string text_;
};

}  // namespace raster::scene
