#include "raster/framebuffer.hpp"

#include <algorithm>
#include <string>

#include "raster/error.hpp"

namespace raster {

namespace {

// Checked before the vectors are sized: a negative int would become a huge
// size_t and fail as std::length_error, outside the error model (error.hpp).
int checked_side(int side, const char* name) {
    if (side < 0) throw Error("Framebuffer: " + std::string(name) + " is " + std::to_string(side) + ", expected >= 0");
    return side;
}

}  // namespace

Framebuffer::Framebuffer(int width, int height)
    : width_(checked_side(width, "width")), height_(checked_side(height, "height")),
      color_(std::size_t(width) * height, 0u),
      depth_(std::size_t(width) * height, 1.0f) {}

void Framebuffer::clear(std::uint32_t rgba, float depth) {
    std::fill(color_.begin(), color_.end(), rgba);
    std::fill(depth_.begin(), depth_.end(), depth);
}

}  // namespace raster
