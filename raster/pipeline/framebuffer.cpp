#include "raster/framebuffer.hpp"

#include <algorithm>

namespace raster {

Framebuffer::Framebuffer(int width, int height)
    : width_(width), height_(height),
      color_(std::size_t(width) * height, 0u),
      depth_(std::size_t(width) * height, 1.0f) {}

void Framebuffer::clear(std::uint32_t rgba, float depth) {
    std::fill(color_.begin(), color_.end(), rgba);
    std::fill(depth_.begin(), depth_.end(), depth);
}

}  // namespace raster
