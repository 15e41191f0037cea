// The image a Renderer draws into: RGBA8 color and 32-bit float depth, both
// row-major with row 0 at the top of the image.
#pragma once

#include <cstddef>
#include <cstdint>

#include "raster/export.hpp"

namespace raster {

// A width x height image: one packed RGBA8 color and one float depth per
// pixel. A value type (copyable, movable); a default-constructed one is
// empty (0 x 0).
class RASTER_API Framebuffer {
public:
    Framebuffer() = default;
    // Color 0 (transparent black), depth 1. Throws raster::Error if width or
    // height is negative.
    Framebuffer(int width, int height);
    Framebuffer(const Framebuffer& other);
    Framebuffer(Framebuffer&& other) noexcept;
    Framebuffer& operator=(Framebuffer other) noexcept;
    ~Framebuffer();

    // The bytes a width x height framebuffer allocates (8 a pixel, rounded
    // up to whole 2 MiB pages plus one for alignment when 2 MiB or more).
    // Throws raster::Error for a negative side, as the constructor does.
    static std::uint64_t memory_needed(int width, int height);

    // In pixels.
    int width() const { return width_; }
    int height() const { return height_; }

    // width() * height() packed pixels, row-major, row 0 at the top: pixel
    // (x, y) is color()[y * width() + x] = R | G << 8 | B << 16 | A << 24
    // (bytes R, G, B, A in memory on a little-endian machine). The renderer
    // writes R, G, B as 8-bit values, sRGB-encoded when RenderOptions::srgb,
    // linear otherwise, and A as the pixel's coverage: 255 where opaque
    // surfaces cover it, the background's alpha where nothing does, between
    // them at a multisampled edge; straight alpha (R, G, B not multiplied
    // by it). A multisampled renderer's framebuffer holds the resolved image.
    const std::uint32_t* color() const { return color_; }
    std::uint32_t* color() { return color_; }
    // width() * height() window-space depths in [0, 1] in the same order:
    // 0 at the near plane, 1 at the far plane and where nothing was drawn;
    // multisampled, a pixel's nearest sample's.
    const float* depth() const { return depth_; }
    float* depth() { return depth_; }

    // The packed color of pixel (x, y). Precondition (not checked):
    // 0 <= x < width(), 0 <= y < height().
    std::uint32_t pixel(int x, int y) const { return color_[std::size_t(y) * std::size_t(width_) + std::size_t(x)]; }

    // Sets every pixel's color to `rgba` (packed as color()) and depth to `depth`.
    void clear(std::uint32_t rgba, float depth = 1.0f);

private:
    void allocate();  // for width_ x height_, contents unset

    int width_ = 0;
    int height_ = 0;
    // One block holds both planes, color then depth (framebuffer.cpp).
    void* block_ = nullptr;
    std::uint32_t* color_ = nullptr;
    float* depth_ = nullptr;
};

}  // namespace raster
