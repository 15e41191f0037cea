// The render target: RGBA8 color and 32-bit float depth, row-major, row 0 at
// the top of the image.
#pragma once

#include <cstdint>
#include <vector>

namespace raster {

class Framebuffer {
public:
    Framebuffer() = default;
    Framebuffer(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }

    // Pixel (x, y) is color()[y * width() + x], packed R | G << 8 | B << 16 | A << 24
    // (bytes R, G, B, A in memory).
    const std::uint32_t* color() const { return color_.data(); }
    std::uint32_t* color() { return color_.data(); }
    // Window-space depth in [0, 1]; cleared to 1 (the far plane).
    const float* depth() const { return depth_.data(); }
    float* depth() { return depth_.data(); }

    std::uint32_t pixel(int x, int y) const { return color_[std::size_t(y) * width_ + x]; }

    void clear(std::uint32_t rgba, float depth = 1.0f);

private:
    int width_ = 0;
    int height_ = 0;
    std::vector<std::uint32_t> color_;
    std::vector<float> depth_;
};

}  // namespace raster
