// The image a Renderer draws into: RGBA8 color and 32-bit float depth, both
// row-major with row 0 at the top of the image.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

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

// The buffers a frame can give beside its color image (docs/outputs.md),
// each asked for by FrameSetup::outputs. Each is what a one-sample render of
// the frame gives at the pixel's center, whatever RendererConfig::samples:
// never averaged, so ids stay exact under anti-aliasing (a multisampled
// frame keeps a depth per pixel center for them). Draws a frame leaves out
// of its outputs (DrawRecord::outputs, for blended objects) write none.
struct OutputRequest {
    bool depth = false;        // FrameOutputs::depth (implies FrameSetup::keep_depth)
    bool normal = false;       // FrameOutputs::normal
    bool object_id = false;    // FrameOutputs::object_id
    bool triangle_id = false;  // FrameOutputs::triangle_id

    bool any() const { return depth || normal || object_id || triangle_id; }
};

// FrameOutputs::triangle_id where no triangle covers the pixel center.
inline constexpr std::uint32_t no_triangle = 0xffffffffu;

// The outputs of the last finished frame (Renderer::outputs), row-major, row
// 0 at the top, as Framebuffer::color: pixel (x, y) is element
// y * width + x (times 3, plus the channel, for the normal). A span is empty
// when the frame did not ask for its buffer.
struct FrameOutputs {
    int width = 0, height = 0;
    // Window depth in [0, 1] at the pixel center, 1 where nothing was drawn
    // (camera_depth, buffer_io.hpp, turns it into camera Z). At one sample
    // it is Framebuffer::depth; multisampled it is the depth the pixel
    // center's own test kept, not the nearest sample's.
    std::span<const float> depth;
    // width * height * 3: the world-space unit shading normal, x, y, z: the
    // interpolated vertex normal renormalized (Gouraud and Phong; the face
    // normal for meshes without normals), or the face normal (flat), as the
    // mesh winds it (not turned toward the viewer). 0, 0, 0 where nothing.
    std::span<const float> normal;
    // The id the draw was given (Renderer::draw_surface; draw_scene: the
    // object's index in the scene plus 1), 0 where nothing was drawn.
    std::span<const std::uint32_t> object_id;
    // The triangle's index in its mesh (Mesh::indices / 3), no_triangle
    // where nothing was drawn.
    std::span<const std::uint32_t> triangle_id;
};

}  // namespace raster
