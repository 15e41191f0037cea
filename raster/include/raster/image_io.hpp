// Writing images. Kept apart from the pipeline: the renderer only fills an
// in-memory framebuffer.
#pragma once

#include <filesystem>

namespace raster {

class Framebuffer;

// Writes the color buffer as an 8-bit RGBA PNG, top row first. The file is
// written to a temporary name in the same folder and renamed into place, so a
// failure never leaves a partial file at `file`. Throws raster::Error naming
// the file on failure.
void write_png(const Framebuffer& framebuffer, const std::filesystem::path& file);

}  // namespace raster
