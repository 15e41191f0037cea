// Writing images. Kept apart from the pipeline: the renderer only fills an
// in-memory framebuffer.
#pragma once

#include <filesystem>

#include "raster/export.hpp"

namespace raster {

class Framebuffer;

// Writes the color buffer as an 8-bit PNG, RGB if every alpha is 255 (as a
// renderer's are) and RGBA otherwise (the bytes as they are, no
// color conversion), top row first; depth is not written. The file is written
// to a temporary name in the same folder and renamed into place, so a failure
// never leaves a partial file at `file` and an existing `file` is replaced
// only by a complete image. Reentrant: concurrent calls are safe, also for the
// same `file` (the last rename wins).
// Throws raster::Error "FILE: cannot write PNG: REASON" if the framebuffer is
// empty or too large for PNG, or the file cannot be created, written or
// renamed (REASON is the system's, e.g. "No such file or directory").
RASTER_API void write_png(const Framebuffer& framebuffer, const std::filesystem::path& file);

}  // namespace raster
