// Writing images. Kept apart from the pipeline: the renderer only fills an
// in-memory framebuffer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <vector>

#include "raster/export.hpp"

namespace raster {

class Framebuffer;

// How hard the PNG encoder compresses (README, "PNG output", for sizes and
// times). Both are lossless and decode to the same pixels.
enum class PngMode : std::uint8_t {
    // Our run-length deflate, deflated in parts on several threads for a
    // large image: the time to a first image depends on it.
    fast,
    // libdeflate at a high level: several times slower, a fraction of the
    // size, for images that are kept (a gallery, docs).
    small,
};

struct PngOptions {
    PngMode mode = PngMode::fast;
    // RGBA even if every alpha is 255: the CLI asks for it when the scene's
    // background is transparent, so that the file's kind does not depend on
    // whether geometry happens to cover every pixel.
    bool alpha = false;
};

// Writes the color buffer as an 8-bit PNG, RGB if every alpha is 255 (as a
// renderer's over an opaque background are) and options.alpha is false,
// RGBA otherwise (the bytes as they are, straight alpha as the renderer
// writes it, no color conversion), top row first; depth is not written. What is at `file`
// is never destroyed:
//   - a regular file (or nothing): the PNG is written to a temporary file in
//     the same folder, synced, and renamed into place, so a failure never
//     leaves a partial file at `file` and an existing file is replaced only
//     by a complete image, with the old file's permission bits (a 0444 file
//     stays 0444);
//   - a symbolic link: followed; the file it names is replaced as above;
//   - anything else (a character device such as /dev/null, a FIFO,
//     /dev/stdout): written in place, streaming, never replaced.
// Any file name is accepted (the extension is the caller's business).
// Reentrant: concurrent calls are safe, also for the same `file` (the last
// rename wins).
// Throws raster::Error "FILE: cannot write PNG: REASON" if the framebuffer is
// empty, or the file cannot be created, written or renamed (REASON is the
// system's, e.g. "No such file or directory", "No space left on device").
RASTER_API void write_png(const Framebuffer& framebuffer, const std::filesystem::path& file,
                          const PngOptions& options = {});

// The same PNG bytes as write_png writes, in memory (for a server that
// sends them on): the same encoder, no file. Reentrant.
// Throws raster::Error "encode_png: REASON" if the framebuffer is empty or
// memory runs out.
RASTER_API std::vector<std::uint8_t> encode_png(const Framebuffer& framebuffer, const PngOptions& options = {});
// Into a stream, as the bytes come (pieces of about 16 KiB). Throws
// raster::Error "encode_png: REASON" if the framebuffer is empty or the
// stream fails (what it has taken by then is a partial PNG).
RASTER_API void encode_png(const Framebuffer& framebuffer, std::ostream& out, const PngOptions& options = {});

}  // namespace raster
