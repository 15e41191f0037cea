// PNG output through stb_image_write. stb only encodes (into our callback);
// the bytes go through a std::FILE we own so that every failed write, flush
// and close is seen (a full disk shows up at any of them), and they go to a
// temporary file renamed over `file` only once complete (image_io.hpp).
#include "raster/image_io.hpp"

#include <atomic>
#include <bit>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>

#include <unistd.h>
#include <zlib.h>

#include "raster/error.hpp"
#include "raster/framebuffer.hpp"

namespace raster {
namespace {

// stb's own deflate searches hard and is the slowest part of writing a frame
// (most of a small render's process time); zlib at level 1 with stb's row
// filters gives files about as small several times faster. Returns a malloc'd
// buffer (stb frees it with STBIW_FREE, i.e. free) or null on failure.
unsigned char* zlib_compress(const unsigned char* data, int size, int* out_size, int /*stb_quality*/) {
    uLongf bound = compressBound(uLong(size));
    auto* out = static_cast<unsigned char*>(std::malloc(bound));
    if (out == nullptr) return nullptr;
    if (compress2(out, &bound, data, uLong(size), Z_BEST_SPEED) != Z_OK || bound > uLongf(INT_MAX)) {
        std::free(out);
        return nullptr;
    }
    *out_size = int(bound);
    return out;
}

}  // namespace
}  // namespace raster

// Static: this TU's private copy, whatever else links a libstb. No stdio: the
// file variants would hide write errors.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#define STBI_WRITE_NO_STDIO
#define STBIW_ZLIB_COMPRESS raster::zlib_compress
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"  // the BMP, TGA, HDR and JPEG writers
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace raster {
namespace {

struct Sink {
    std::FILE* stream;
    int error = 0;  // errno of the first failed write
};

void write_bytes(void* context, void* data, int size) {
    Sink& sink = *static_cast<Sink*>(context);
    if (sink.error != 0) return;
    if (std::fwrite(data, 1, std::size_t(size), sink.stream) != std::size_t(size)) {
        sink.error = errno != 0 ? errno : EIO;
    }
}

}  // namespace

void write_png(const Framebuffer& framebuffer, const std::filesystem::path& file) {
    const auto failure = [&](const std::string& reason) {
        return Error(file.string() + ": cannot write PNG: " + reason);
    };
    const int width = framebuffer.width();
    const int height = framebuffer.height();
    if (width <= 0 || height <= 0) throw failure("the framebuffer is empty");
    // stb_image_write sizes its buffers with int: rows of 4 bytes plus a
    // filter byte each.
    if (std::int64_t(width) * 4 + 1 > INT_MAX / std::int64_t(height)) throw failure("the image is too large");
    // Framebuffer pixels are R | G << 8 | B << 16 | A << 24, which is the byte
    // order R, G, B, A that stb expects only on a little-endian machine.
    static_assert(std::endian::native == std::endian::little, "write_png passes the color buffer to stb as bytes");

    // Unique within the process (counter) and across processes (pid), so that
    // concurrent writers of one file never share a temporary.
    static std::atomic<unsigned> counter{0};
    std::filesystem::path temporary = file;
    temporary += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);

    errno = 0;
    // "x": never truncate a file that happens to have the temporary's name.
    std::FILE* stream = std::fopen(temporary.c_str(), "wbx");
    if (!stream) throw failure(std::strerror(errno));

    Sink sink{stream};
    const int encoded = stbi_write_png_to_func(write_bytes, &sink, width, height, 4, framebuffer.color(), width * 4);
    std::string reason;
    if (sink.error != 0) {
        reason = std::strerror(sink.error);
    } else if (encoded == 0) {
        reason = "out of memory while encoding";  // stb's only failure once the arguments are valid
    }
    if (std::fflush(stream) != 0 && reason.empty()) reason = std::strerror(errno);
    if (std::fclose(stream) != 0 && reason.empty()) reason = std::strerror(errno);
    if (reason.empty()) {
        std::error_code error;
        std::filesystem::rename(temporary, file, error);
        if (!error) return;
        reason = error.message();
    }
    std::remove(temporary.c_str());
    throw failure(reason);
}

}  // namespace raster
