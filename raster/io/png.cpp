// PNG output (ISO/IEC 15948): the signature, IHDR, the filtered rows as one
// zlib stream (RFC 1950) in IDAT chunks, IEND. Rows are filtered one at a
// time into a row buffer, summed (Adler-32, io/checksum.hpp) and deflated by
// our own run-length encoder (io/deflate.hpp), and each chunk gets its
// CRC-32 (io/checksum.hpp, libdeflate's): no zlib. On Up-filtered renders it makes files within
// 0.3% of zlib's level 1 with Z_RLE, in a quarter of its CPU time (bench/,
// deflate_rle and deflate_zlib_rle). Nothing image-sized is
// allocated: the first part's compressed bytes go to the file as they
// come, in pieces of 16 KiB, and only the other parts' are held until their
// turn. On the VMs we measure on a page fault costs about 13 us, so fresh
// memory is what makes an encoder slow (stb_image_write's three image-sized
// buffers were most of a small render's process time; zlib's own state is a
// quarter megabyte per stream). The bytes go to an io::OutputFile, which
// never destroys what is at the path (io/output_file.hpp).
#include "raster/image_io.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <new>
#include <ostream>
#include <span>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <libdeflate.h>

#include "io/buffer_shape.hpp"
#include "io/checksum.hpp"
#include "io/deflate.hpp"
#include "io/output_file.hpp"
#include "raster/buffer_io.hpp"
#include "raster/error.hpp"
#include "raster/framebuffer.hpp"

namespace raster {
namespace {

// Where a PNG's bytes go (a file, a byte vector, a std::ostream): false
// once they cannot be taken.
using Write = std::function<bool(const void* data, std::size_t size)>;

class PngStream {
public:
    explicit PngStream(const Write& write) : write_(write) {}

    bool ok() const { return ok_; }

    void bytes(const void* data, std::size_t size) {
        if (ok_ && size > 0) ok_ = write_(data, size);
    }

    // Length, type, data, and the CRC-32 of type and data, all big-endian.
    void chunk(const char (&type)[5], const unsigned char* data, std::size_t size) {
        const std::array<unsigned char, 4> length = big_endian(std::uint32_t(size));
        bytes(length.data(), length.size());
        bytes(type, 4);
        bytes(data, size);
        std::uint32_t crc = io::crc32_update(0, std::span(reinterpret_cast<const unsigned char*>(type), 4));
        crc = io::crc32_update(crc, std::span(data, size));
        const std::array<unsigned char, 4> check = big_endian(crc);
        bytes(check.data(), check.size());
    }

    static std::array<unsigned char, 4> big_endian(std::uint32_t v) {
        return {static_cast<unsigned char>(v >> 24), static_cast<unsigned char>(v >> 16),
                static_cast<unsigned char>(v >> 8), static_cast<unsigned char>(v)};
    }

private:
    const Write& write_;
    bool ok_ = true;
};

// The image as PNG rows: RGB (color type 2) when every pixel is opaque, as
// a render's over an opaque background are, and RGBA wanted, else RGBA
// (type 6). Dropping a constant alpha byte is a
// quarter less data to filter and deflate, which is most of writing a file.
struct Image {
    const Framebuffer& fb;
    int channels;  // 3 or 4

    Image(const Framebuffer& framebuffer, bool alpha)
        : fb(framebuffer), channels(!alpha && opaque(framebuffer) ? 3 : 4) {}

    static bool opaque(const Framebuffer& fb) {
        const std::uint32_t* p = fb.color();
        std::uint32_t alpha = 0xff000000u;
        for (std::size_t i = 0, n = std::size_t(fb.width()) * std::size_t(fb.height()); i < n; ++i) alpha &= p[i];
        return alpha == 0xff000000u;
    }
    // A row's bytes: the filter type, then the pixels.
    std::uint64_t row_bytes() const { return std::uint64_t(fb.width()) * std::uint64_t(channels) + 1; }
};

// Each byte of p minus that of a, modulo 256 (SWAR: no borrow crosses a
// byte; Hacker's Delight 2-18), for two pixels at a time.
std::uint64_t byte_difference(std::uint64_t p, std::uint64_t a) {
    constexpr std::uint64_t high = 0x8080808080808080u;
    return ((p | high) - (a & ~high)) ^ ((p ^ ~a) & high);
}

// Filter 2 (Up: each byte minus the byte above it, ISO/IEC 15948 9.2) for
// every row: it flattens the background and smooth shading to runs of zeros
// that a run-length deflate codes fast. Measured on the 512x512 bunny (with
// zlib's Z_RLE): 141 KB against 135 KB for stb_image_write's per-row choice
// among the five filters, in a third of the time. Two pixels at a time on a
// little-endian machine, where a pixel's bytes are R, G, B, A in memory
// (Framebuffer::color): stored as 8 bytes (for RGB the second pixel's
// channels moved down over the first's alpha), moving on by 2 * Channels,
// so `out` has up to 5 bytes to spare after the row.
template <int Channels>
void filter_pixels(const std::uint32_t* line, const std::uint32_t* above, int width, unsigned char* out) {
    if constexpr (std::endian::native != std::endian::little) {
        for (int x = 0; x < width; ++x) {
            const std::uint32_t p = line[x], a = above != nullptr ? above[x] : 0u;  // above row 0: zero
            for (int c = 0; c < Channels; ++c) *out++ = static_cast<unsigned char>((p >> (8 * c)) - (a >> (8 * c)));
        }
        return;
    }
    const auto store = [&](std::uint64_t p, std::uint64_t a) {
        std::uint64_t d = byte_difference(p, a);
        if constexpr (Channels == 3) d = (d & 0xffffffu) | (d >> 8 & 0xffffff000000u);
        std::memcpy(out, &d, 8);
        out += 2 * Channels;
    };
    const auto load = [](const std::uint32_t* pixels) {
        std::uint64_t v;
        std::memcpy(&v, pixels, 8);
        return v;
    };
    int x = 0;
    if (above == nullptr) {
        for (; x + 2 <= width; x += 2) store(load(line + x), 0);  // above row 0: zero
    } else {
        for (; x + 2 <= width; x += 2) store(load(line + x), load(above + x));
    }
    if (x < width) store(line[x], above != nullptr ? above[x] : 0u);  // an odd width's last pixel
}

// Row y filtered into `row` (row_bytes() and 5 to spare).
void filter_row(const Image& image, int y, unsigned char* row) {
    const int width = image.fb.width();
    const std::uint32_t* line = image.fb.color() + std::size_t(y) * std::size_t(width);
    const std::uint32_t* above = y == 0 ? nullptr : line - width;
    row[0] = 2;
    if (image.channels == 4) filter_pixels<4>(line, above, width, row + 1);
    else filter_pixels<3>(line, above, width, row + 1);
}

// Compressed bytes are passed on in pieces of about this size: a part
// written straight to the file needs no more memory than that, and one held
// for later is held as a list of pieces that are never copied.
constexpr std::size_t piece_bytes = 16 * 1024;

// Rows [first, last) of the image data, deflated on their own.
struct Part {
    int first = 0, last = 0;
    std::vector<std::vector<unsigned char>> pieces;  // raw deflate, if not written at once
    std::uint32_t adler = 1;                         // Adler-32 of the filtered rows
    bool ok = false;
};

// Compresses a part as raw deflate (no zlib header or trailer) ending on a
// byte boundary: a non-final part ends as with Z_SYNC_FLUSH and the stream
// goes on in the next part's blocks; the last part ends with the final
// block. Each part starts with an empty window, so parts compress a little
// worse than one stream would. The pieces go to `out` as IDAT chunks if it
// is given (every part before this one is written), else to part.pieces.
constexpr std::size_t spare = 5;  // the bytes filter_pixels stores past a row

void deflate_part(const Image& image, bool final, Part& part, PngStream* out) try {
    std::vector<unsigned char> buffer(image.row_bytes() + spare);
    const std::span<const unsigned char> row(buffer.data(), buffer.size() - spare);
    io::RleDeflater deflater;
    const auto pass_on = [&] {
        const std::span<const unsigned char> piece = deflater.output();
        if (out != nullptr) out->chunk("IDAT", piece.data(), piece.size());
        else part.pieces.emplace_back(piece.begin(), piece.end());
        deflater.clear_output();
    };
    for (int y = part.first; y < part.last; ++y) {
        filter_row(image, y, buffer.data());
        part.adler = io::adler32_update(part.adler, row);
        deflater.write(row);
        if (deflater.output().size() >= piece_bytes) pass_on();
    }
    deflater.finish(final);
    pass_on();
    part.ok = true;
} catch (const std::bad_alloc&) {
    part.ok = false;
}

// The zlib stream (RFC 1950) of the filtered rows as IDAT chunks, its parts
// deflated on up to one thread per core and joined: header, each part's
// blocks, the Adler-32 of the whole combined from the parts'. This thread
// deflates the first part straight into the file, then writes the pieces of
// the parts the other threads deflated, in order. Returns false if an
// allocation fails.
bool write_image_data(PngStream& out, const Image& image) {
    const int height = image.fb.height();
    const std::uint64_t bytes = std::uint64_t(height) * image.row_bytes();
    // A helper thread costs its start and the first touches of its stack and
    // buffers (tens of page faults), and must get a core: with 256 KiB parts
    // write_png/512x512 (768 KiB of rows, 2 parts) took 2.0 ms on a nearly
    // idle 2-core VM but 5.8 to 6.9 ms on a busy one, where one part took
    // 2.1 to 2.3 ms.
    constexpr std::uint64_t min_part_bytes = 1024 * 1024;
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const int count = int(std::clamp<std::uint64_t>(bytes / min_part_bytes, 1, std::min(cores, 8u)));
    std::vector<Part> parts(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) {
        parts[std::size_t(i)].first = int(std::int64_t(height) * i / count);
        parts[std::size_t(i)].last = int(std::int64_t(height) * (i + 1) / count);
    }
    std::vector<std::thread> helpers;
    try {
        for (int i = 1; i < count; ++i)
            helpers.emplace_back(deflate_part, std::cref(image), i == count - 1, std::ref(parts[std::size_t(i)]),
                                 nullptr);
    } catch (const std::system_error&) {
        // No thread to be had: this thread deflates the rest below.
    }
    // CMF 0x78: deflate, 32 KiB window; FLG 0x01: fastest level, no
    // dictionary, and CMF * 256 + FLG a multiple of 31.
    static constexpr unsigned char zlib_header[] = {0x78, 0x01};
    out.chunk("IDAT", zlib_header, sizeof zlib_header);
    for (std::size_t i = 0; i < parts.size(); ++i) {
        Part& part = parts[i];
        if (i == 0 || i > helpers.size()) {
            deflate_part(image, i + 1 == parts.size(), part, &out);
            continue;
        }
        helpers[i - 1].join();
        for (const std::vector<unsigned char>& piece : part.pieces) out.chunk("IDAT", piece.data(), piece.size());
    }

    std::uint32_t adler = parts[0].adler;
    for (std::size_t i = 1; i < parts.size(); ++i) {
        const std::uint64_t length = std::uint64_t(parts[i].last - parts[i].first) * image.row_bytes();
        adler = io::adler32_combine(adler, parts[i].adler, length);
    }
    for (const Part& part : parts)
        if (!part.ok) return false;
    const std::array<unsigned char, 4> trailer = PngStream::big_endian(adler);
    out.chunk("IDAT", trailer.data(), trailer.size());
    return true;
}

// libdeflate's level for PngMode::small (README, "PNG output": sizes and
// times of levels 9 and 12 on the default scene).
constexpr int small_level = 12;

// PngMode::small: every row filtered into one image-sized buffer and
// compressed as one zlib stream by libdeflate, whose compressor takes its
// input whole. Returns false if memory runs out.
bool write_image_data_small(PngStream& out, const Image& image) try {
    const std::size_t row_bytes = std::size_t(image.row_bytes());
    const std::size_t size = row_bytes * std::size_t(image.fb.height());
    std::vector<unsigned char> rows(size + spare);
    for (int y = 0; y < image.fb.height(); ++y) filter_row(image, y, rows.data() + std::size_t(y) * row_bytes);
    const std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> compressor(
        libdeflate_alloc_compressor(small_level), libdeflate_free_compressor);
    if (!compressor) return false;
    std::vector<unsigned char> stream(libdeflate_zlib_compress_bound(compressor.get(), size));
    const std::size_t length =
        libdeflate_zlib_compress(compressor.get(), rows.data(), size, stream.data(), stream.size());
    if (length == 0) return false;  // cannot happen: the buffer has the bound's size
    for (std::size_t at = 0; at < length; at += piece_bytes)
        out.chunk("IDAT", stream.data() + at, std::min(piece_bytes, length - at));
    return true;
} catch (const std::bad_alloc&) {
    return false;
}

// What encode() found wrong, if anything: a failed write is the sink's to
// explain.
enum class Encoded { ok, write_failed, out_of_memory };

// The signature and IHDR: width, height, bit depth, color type, deflate,
// adaptive filtering, no interlace.
void write_header(PngStream& out, int width, int height, unsigned char bit_depth, unsigned char color_type) {
    static constexpr unsigned char signature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    out.bytes(signature, sizeof signature);
    unsigned char header[13] = {0, 0, 0, 0, 0, 0, 0, 0, bit_depth, color_type, 0, 0, 0};
    std::memcpy(header, PngStream::big_endian(std::uint32_t(width)).data(), 4);
    std::memcpy(header + 4, PngStream::big_endian(std::uint32_t(height)).data(), 4);
    out.chunk("IHDR", header, sizeof header);
}

Encoded encode(const Framebuffer& framebuffer, const PngOptions& options, const Write& write) {
    PngStream out(write);
    // Bit depth 8, color type 2 (RGB) or 6 (RGBA).
    const Image image(framebuffer, options.alpha);
    write_header(out, framebuffer.width(), framebuffer.height(), 8, image.channels == 3 ? 2 : 6);
    const bool encoded =
        options.mode == PngMode::small ? write_image_data_small(out, image) : write_image_data(out, image);
    out.chunk("IEND", nullptr, 0);
    if (!out.ok()) return Encoded::write_failed;
    return encoded ? Encoded::ok : Encoded::out_of_memory;
}

// The level of 16-bit buffers: depth maps and id images are smooth or
// piecewise constant, and compress well without PngMode::small's cost.
constexpr int gray16_level = 6;

// A 16-bit grayscale PNG (color type 0), each row Up-filtered (bytewise,
// as the format filters any bit depth) and compressed by libdeflate whole.
Encoded encode_gray16(BufferView<std::uint16_t> buffer, const Write& write) try {
    PngStream out(write);
    write_header(out, buffer.width, buffer.height, 16, 0);
    const std::size_t row_bytes = 1 + 2 * std::size_t(buffer.width);
    std::vector<unsigned char> rows(row_bytes * std::size_t(buffer.height));
    for (int y = 0; y < buffer.height; ++y) {
        unsigned char* row = rows.data() + std::size_t(y) * row_bytes;
        row[0] = 2;  // Up
        const std::uint16_t* line = buffer.values.data() + std::size_t(y) * std::size_t(buffer.width);
        for (int x = 0; x < buffer.width; ++x) {
            const std::uint16_t v = line[x], above = y > 0 ? line[x - buffer.width] : 0;
            row[1 + 2 * x] = static_cast<unsigned char>((v >> 8) - (above >> 8));
            row[2 + 2 * x] = static_cast<unsigned char>(v - above);
        }
    }
    const std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> compressor(
        libdeflate_alloc_compressor(gray16_level), libdeflate_free_compressor);
    if (!compressor) return Encoded::out_of_memory;
    std::vector<unsigned char> stream(libdeflate_zlib_compress_bound(compressor.get(), rows.size()));
    const std::size_t length =
        libdeflate_zlib_compress(compressor.get(), rows.data(), rows.size(), stream.data(), stream.size());
    for (std::size_t at = 0; at < length; at += piece_bytes)
        out.chunk("IDAT", stream.data() + at, std::min(piece_bytes, length - at));
    out.chunk("IEND", nullptr, 0);
    return out.ok() ? Encoded::ok : Encoded::write_failed;
} catch (const std::bad_alloc&) {
    return Encoded::out_of_memory;
}

// encode_png into `write`; `write_failure` says why a write failed.
void encode_png_to(const Framebuffer& framebuffer, const PngOptions& options, const Write& write,
                   const char* write_failure) {
    if (framebuffer.width() <= 0 || framebuffer.height() <= 0) throw Error("encode_png: the framebuffer is empty");
    switch (encode(framebuffer, options, write)) {
        case Encoded::ok: return;
        case Encoded::write_failed: throw Error(std::string("encode_png: ") + write_failure);
        case Encoded::out_of_memory: throw Error("encode_png: out of memory while encoding");
    }
}

}  // namespace

void write_png(const Framebuffer& framebuffer, const std::filesystem::path& file, const PngOptions& options) {
    if (framebuffer.width() <= 0 || framebuffer.height() <= 0)
        throw Error(file.string() + ": cannot write PNG: the framebuffer is empty");
    io::OutputFile out(file, "PNG");
    const Encoded result =
        encode(framebuffer, options, [&](const void* data, std::size_t size) { return out.write(data, size); });
    // The encoder's only failure; a failed write is reported by commit().
    if (result == Encoded::out_of_memory) out.fail("out of memory while encoding");
    out.commit();
}

std::vector<std::uint8_t> encode_png(const Framebuffer& framebuffer, const PngOptions& options) {
    std::vector<std::uint8_t> bytes;
    encode_png_to(
        framebuffer, options,
        [&](const void* data, std::size_t size) {
            try {
                const auto* p = static_cast<const std::uint8_t*>(data);
                bytes.insert(bytes.end(), p, p + size);
                return true;
            } catch (const std::bad_alloc&) {
                return false;
            }
        },
        "out of memory");
    return bytes;
}

void encode_png(const Framebuffer& framebuffer, std::ostream& out, const PngOptions& options) {
    encode_png_to(
        framebuffer, options,
        [&](const void* data, std::size_t size) {
            // The encoder's helper threads must be joined: no exception may leave
            // a write, even from a stream set to throw.
            try {
                out.write(static_cast<const char*>(data), std::streamsize(size));
                return bool(out);
            } catch (...) {
                return false;
            }
        },
        "the output stream failed");
}

void encode_png16(std::ostream& out, BufferView<std::uint16_t> buffer) {
    io::checked_size(buffer, "encode_png16");
    if (buffer.channels != 1) throw Error("encode_png16: expected one channel, got " + std::to_string(buffer.channels));
    const Encoded result = encode_gray16(buffer, [&](const void* data, std::size_t size) {
        out.write(static_cast<const char*>(data), std::streamsize(size));
        return bool(out);
    });
    if (result == Encoded::write_failed) throw Error("encode_png16: the output stream failed");
    if (result == Encoded::out_of_memory) throw Error("encode_png16: out of memory while encoding");
}

}  // namespace raster
