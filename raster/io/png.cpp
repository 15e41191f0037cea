// PNG output (ISO/IEC 15948): the signature, IHDR, the filtered rows as one
// zlib stream cut into IDAT chunks, IEND. Encoded row by row straight into
// the file, so writing holds one row and one chunk (256 KiB) in memory, not
// copies of the image: a fresh buffer costs a page fault per 4 KiB, which
// made stb_image_write's in-memory encoder (filtered image, deflate output,
// PNG buffer) most of a small render's process time. The bytes go through a
// std::FILE we own so that every failed write, flush and close is seen (a
// full disk shows up at any of them), into a temporary file renamed over
// `file` only once complete (image_io.hpp).
#include "raster/image_io.hpp"

#include <array>
#include <atomic>
#include <bit>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>
#include <zlib.h>

#include "raster/error.hpp"
#include "raster/framebuffer.hpp"

namespace raster {
namespace {

constexpr std::size_t chunk_bytes = 256 * 1024;  // IDAT payload

class PngStream {
public:
    explicit PngStream(std::FILE* stream) : stream_(stream) {}

    int error() const { return error_; }

    void bytes(const void* data, std::size_t size) {
        if (error_ == 0 && size > 0 && std::fwrite(data, 1, size, stream_) != size) error_ = errno != 0 ? errno : EIO;
    }

    // Length, type, data, and the CRC-32 of type and data, all big-endian.
    void chunk(const char (&type)[5], const unsigned char* data, std::size_t size) {
        const std::array<unsigned char, 4> length = big_endian(std::uint32_t(size));
        bytes(length.data(), length.size());
        bytes(type, 4);
        bytes(data, size);
        uLong crc = crc32(0, reinterpret_cast<const Bytef*>(type), 4);
        if (size > 0) crc = crc32(crc, data, uInt(size));  // a null buffer would reset it
        const std::array<unsigned char, 4> check = big_endian(std::uint32_t(crc));
        bytes(check.data(), check.size());
    }

    static std::array<unsigned char, 4> big_endian(std::uint32_t v) {
        return {static_cast<unsigned char>(v >> 24), static_cast<unsigned char>(v >> 16),
                static_cast<unsigned char>(v >> 8), static_cast<unsigned char>(v)};
    }

private:
    std::FILE* stream_;
    int error_ = 0;  // errno of the first failed write
};

// The zlib stream of the filtered rows, as IDAT chunks. Every row uses
// filter 2 (Up: each byte minus the byte above it, ISO/IEC 15948 9.2),
// which flattens the background and smooth shading to runs of zeros that
// deflate's run-length mode (Z_RLE, level 1) codes fast. Measured on the
// 512x512 bunny: 141 KB against 135 KB for stb's per-row choice among the
// five filters, in a third of the time. Returns false if zlib fails (memory).
bool write_image_data(PngStream& out, const Framebuffer& fb) {
    const std::size_t row_bytes = std::size_t(fb.width()) * 4;
    const auto* pixels = reinterpret_cast<const unsigned char*>(fb.color());
    std::vector<unsigned char> row(row_bytes + 1);
    std::vector<unsigned char> chunk(chunk_bytes);
    z_stream z{};
    if (deflateInit2(&z, Z_BEST_SPEED, Z_DEFLATED, 15, 8, Z_RLE) != Z_OK) return false;
    z.next_out = chunk.data();
    z.avail_out = uInt(chunk.size());
    bool ok = true;
    const auto drain = [&](int flush) {
        for (;;) {
            const int status = deflate(&z, flush);
            if (status == Z_STREAM_ERROR) return false;
            if (z.avail_out == 0 || status == Z_STREAM_END) {
                out.chunk("IDAT", chunk.data(), chunk.size() - z.avail_out);
                z.next_out = chunk.data();
                z.avail_out = uInt(chunk.size());
            }
            if (status == Z_STREAM_END || (flush == Z_NO_FLUSH && z.avail_in == 0)) return true;
        }
    };
    row[0] = 2;  // Up
    for (int y = 0; y < fb.height() && ok; ++y) {
        const unsigned char* line = pixels + std::size_t(y) * row_bytes;
        if (y == 0) {
            std::memcpy(row.data() + 1, line, row_bytes);  // above the first row is zero
        } else {
            const unsigned char* above = line - row_bytes;
            for (std::size_t i = 0; i < row_bytes; ++i) row[i + 1] = static_cast<unsigned char>(line[i] - above[i]);
        }
        z.next_in = row.data();
        z.avail_in = uInt(row.size());
        ok = drain(Z_NO_FLUSH);
    }
    ok = ok && drain(Z_FINISH);
    deflateEnd(&z);
    return ok;
}

}  // namespace

void write_png(const Framebuffer& framebuffer, const std::filesystem::path& file) {
    const auto failure = [&](const std::string& reason) {
        return Error(file.string() + ": cannot write PNG: " + reason);
    };
    const int width = framebuffer.width();
    const int height = framebuffer.height();
    if (width <= 0 || height <= 0) throw failure("the framebuffer is empty");
    // zlib takes a row (4 bytes a pixel and the filter byte) as one uInt.
    if (std::uint64_t(width) * 4 + 1 > UINT_MAX) throw failure("the image is too large");
    // Framebuffer pixels are R | G << 8 | B << 16 | A << 24, which is the byte
    // order R, G, B, A of a PNG pixel only on a little-endian machine.
    static_assert(std::endian::native == std::endian::little, "write_png encodes the color buffer's bytes");

    // Unique within the process (counter) and across processes (pid), so that
    // concurrent writers of one file never share a temporary.
    static std::atomic<unsigned> counter{0};
    std::filesystem::path temporary = file;
    temporary += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);

    errno = 0;
    // "x": never truncate a file that happens to have the temporary's name.
    std::FILE* stream = std::fopen(temporary.c_str(), "wbx");
    if (!stream) throw failure(std::strerror(errno));

    PngStream out(stream);
    static constexpr unsigned char signature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    out.bytes(signature, sizeof signature);
    // Width, height, bit depth 8, color type 6 (RGBA), deflate, adaptive
    // filtering, no interlace.
    unsigned char header[13] = {0, 0, 0, 0, 0, 0, 0, 0, 8, 6, 0, 0, 0};
    std::memcpy(header, PngStream::big_endian(std::uint32_t(width)).data(), 4);
    std::memcpy(header + 4, PngStream::big_endian(std::uint32_t(height)).data(), 4);
    out.chunk("IHDR", header, sizeof header);
    const bool encoded = write_image_data(out, framebuffer);
    out.chunk("IEND", nullptr, 0);
    std::string reason;
    if (out.error() != 0) {
        reason = std::strerror(out.error());
    } else if (!encoded) {
        reason = "out of memory while encoding";  // zlib's only failure once the arguments are valid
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
