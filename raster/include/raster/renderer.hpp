// Raster: a software rasterizer.
//
// Conventions
// - Space: world space is right-handed, +Y up. Clip space is OpenGL's:
//   a point is inside when -w <= x, y, z <= w.
// - Window: x_w = (x_ndc + 1) / 2 * width, y_w = (1 - y_ndc) / 2 * height, so
//   row 0 is the top of the image. Pixel (i, j) has its center at
//   (i + 0.5, j + 0.5). Depth is z_w = (z_ndc + 1) / 2 (glDepthRange(0, 1)),
//   stored as 32-bit float, cleared to 1, clamped to [0, 1] between the
//   vertices and tested with LESS before shading.
// - Vertices snap to 1/256 pixel (8 subpixel bits). Coverage is decided
//   exactly on the snapped positions with integer edge functions.
// - Fill rule: top-left (as in D3D10 and OpenGL implementations). A pixel
//   center on an edge is covered only if the edge is a top edge (horizontal,
//   above the interior) or a left edge, so triangles sharing an edge or a
//   vertex cover every pixel exactly once.
// - Facing: a triangle is front facing when its vertices wind
//   counter-clockwise in NDC (x right, y up), as glFrontFace(GL_CCW).
// - Limits: width and height 1 to 16384. Clip-space coordinates are
//   unrestricted: near and far planes always clip; triangles reaching past a
//   guard band of +-16384 pixels around the image center are clipped against
//   it, so snapped coordinates stay below 2^15 pixels and every edge function
//   fits a 64-bit integer exactly (and a 32-bit one within an 8x8 block).
//   Triangles with non-finite coordinates are dropped.
// - Limits checked before any work: a draw takes at most max_draw_vertices
//   positions and max_draw_triangles triangles; a renderer needs
//   Renderer::memory_needed(width, height) bytes (16 per pixel, 4 GiB at
//   16384 x 16384, plus about 7 MiB) and refuses (raster::Error) an image
//   needing more than the machine's physical memory or the process's
//   address-space limit (RLIMIT_AS), instead of failing or being killed later.
// - Shading follows the lighting equation of docs/scene-format.md; colors are
//   clamped to [0, 1] and rounded to 8 bits, sRGB-encoded first if asked.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "raster/framebuffer.hpp"
#include "raster/types.hpp"

namespace raster {

// What one frame did; counts are summed over its draws.
struct FrameStats {
    std::uint64_t triangles_in = 0;    // submitted
    std::uint64_t triangles_clipped = 0;  // cut by the near/far/guard-band planes
    std::uint64_t triangles_culled = 0;   // facing, zero area, outside the frustum, non-finite
    std::uint64_t triangles_drawn = 0;    // reached the rasterizer (after clipping)
    std::uint64_t pixels_shaded = 0;      // passed the depth test
};

// What every draw of a frame shares.
struct FrameSetup {
    Camera camera;
    std::span<const Light> lights;  // must stay alive until end_frame()
    RenderOptions options;
    glm::vec3 background{0.0f};     // linear RGB; sRGB-encoded when options.srgb
};

// Per draw: the transformed vertices take 52 bytes each, so at most 3.25 GiB;
// 3 * max_draw_triangles indices fit 32 bits with room to spare.
inline constexpr std::size_t max_draw_vertices = std::size_t(1) << 26;
inline constexpr std::size_t max_draw_triangles = std::size_t(1) << 28;

// Owns a framebuffer and draws into it. Not thread-safe: use one renderer per
// thread; distinct renderers share nothing.
class Renderer {
public:
    // Throws raster::Error if the size is outside 1 to 16384 or the memory
    // it needs is not available (Conventions, Limits).
    Renderer(int width, int height);
    ~Renderer();
    Renderer(Renderer&&) noexcept;
    Renderer& operator=(Renderer&&) noexcept;

    // Clears color to `setup.background` and depth to 1, and fixes camera,
    // lights and options for the draws that follow.
    void begin_frame(const FrameSetup& setup);
    // Draws a mesh with a material and model matrix. Throws raster::Error,
    // before drawing anything, if an index is out of range, the normals do
    // not match the positions or the mesh is past the draw limits.
    // The mesh may be released as soon as draw() returns.
    void draw(const Mesh& mesh, const Material& material, const glm::mat4& model);
    // Finishes every pending draw; the framebuffer is complete afterwards.
    void end_frame();

    const Framebuffer& framebuffer() const;
    const FrameStats& stats() const;

    // Bytes a renderer of this size allocates: framebuffer, render target,
    // tile bins and the triangle batch.
    static std::uint64_t memory_needed(int width, int height);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace raster
