// Raster: a software rasterizer.
//
// Conventions
// - Space: world space is right-handed, +Y up. Clip space is OpenGL's:
//   a point is inside when -w <= x, y, z <= w.
// - Window: x_w = (x_ndc + 1) / 2 * width, y_w = (1 - y_ndc) / 2 * height, so
//   row 0 is the top of the image. Pixel (i, j) has its center at
//   (i + 0.5, j + 0.5), so OpenCV's pixel coordinates (u, v), whose pixel
//   centers are integers (Intrinsics, types.hpp), are window (u + 0.5,
//   v + 0.5). Depth is z_w = (z_ndc + 1) / 2 (glDepthRange(0, 1)),
//   stored as 32-bit float, cleared to 1, clamped to [0, 1] between the
//   vertices and tested with LESS before shading.
// - Vertices snap to 1/256 pixel (8 subpixel bits). Coverage is decided
//   exactly on the snapped positions with integer edge functions.
// - Fill rule: top-left (as in D3D10 and OpenGL implementations). A pixel
//   center on an edge is covered only if the edge is a top edge (horizontal,
//   above the interior) or a left edge, so triangles sharing an edge or a
//   vertex cover every pixel exactly once.
// - Multisampling (RendererConfig::samples > 1): coverage and depth per
//   sample at the standard Direct3D 11 / Vulkan positions (multiples of 1/16
//   pixel, so exact at 8 subpixel bits), with the same fill rule, so shared
//   edges cover every sample exactly once; shading once per pixel and
//   triangle at the pixel center; the framebuffer gets the resolve: the mean
//   of the samples' premultiplied linear RGBA, alpha divided out, encoded
//   and rounded (docs/scene-format.md, "render").
// - Facing: a triangle is front facing when its vertices wind
//   counter-clockwise in NDC (x right, y up), as glFrontFace(GL_CCW).
// - Limits: width and height 1 to max_image_side (16384, limits.hpp). Clip-space coordinates are
//   unrestricted: near and far planes always clip; triangles reaching past a
//   guard band of +-16384 pixels around the image center are clipped against
//   it, so snapped coordinates stay below 2^15 pixels and every edge function
//   fits a 64-bit integer exactly (and a 32-bit one within an 8x8 block).
//   Triangles with non-finite coordinates are dropped.
// - Limits checked before any work: a draw takes at most max_draw_vertices
//   positions and max_draw_triangles triangles; a renderer needs
//   Renderer::memory_needed(width, height) bytes (8 per pixel, 2 GiB at
//   16384 x 16384, plus about 7 MiB; 12 more per sample when multisampled:
//   1920 x 1080 at 16 samples is about 400 MB) and refuses (raster::Error)
//   an image needing more than the machine's physical memory or the process's
//   address-space limit (RLIMIT_AS), instead of failing or being killed later.
// - Shading follows the lighting equation of docs/scene-format.md; colors are
//   clamped to [0, 1] and rounded to 8 bits, sRGB-encoded first if asked.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "raster/export.hpp"
#include "raster/framebuffer.hpp"
#include "raster/isa.hpp"
#include "raster/limits.hpp"
#include "raster/types.hpp"

namespace raster {

// What every draw of a frame shares.
struct FrameSetup {
    Camera camera;
    // Any number of lights, in the order the lighting equation sums them. The
    // renderer keeps only the span: the lights must stay alive and unchanged
    // until end_frame().
    std::span<const Light> lights;
    RenderOptions options{};
    glm::vec3 background{0.0f};  // linear RGB in [0, 1]; sRGB-encoded when options.srgb
    // False: after end_frame() the framebuffer's depth is unspecified where
    // the frame drew (color is not affected), as with a depth attachment
    // the frame discards. Saves writing 4 of the 8 bytes per drawn pixel
    // at the end of the frame, for callers that read only color.
    bool keep_depth = true;
    // The background's straight alpha in [0, 1]: below 1, the pixels no
    // triangle covers fully are (partly) transparent (Framebuffer::color).
    float background_alpha = 1.0f;
    // What casts shadows for the lights with shadow.enabled: begin_frame()
    // draws their maps from these (every triangle, no culling) before any
    // draw(), in the light frame of docs/scene-format.md ("Shadows"), whose
    // scene bounds are these meshes' world-space box. A scene's casters are
    // every object it draws (draw_scene). Only read by begin_frame().
    std::span<const ShadowCaster> shadow_casters{};
    // The buffers beside the color image this frame computes, in the color
    // pass (framebuffer.hpp, FrameOutputs); none by default, and a frame
    // that asks for none does no work for them.
    OutputRequest outputs{};
    // How many draw() and draw_surface() calls the frame makes, if the
    // caller knows (0: not said). A multisampled frame then knows its last
    // draw, and does not keep the samples of the tiles no later triangle
    // reaches (draw_scene says it). A draw past this count throws
    // raster::Error.
    std::size_t draws = 0;
};

// How a renderer runs; fixed when it is created. The defaults suit most uses.
struct RendererConfig {
    Isa isa = Isa::automatic;
    // Threads that render, the calling thread included: 1 starts no worker
    // thread at all; 0 takes the RASTER_THREADS environment variable if set,
    // else std::thread::hardware_concurrency(). At most 256. The image is
    // bit-identical for every count.
    int threads = 0;
    // Samples per pixel: 1, 2, 4, 8 or 16 (valid_sample_count, limits.hpp),
    // at the standard positions (docs/scene-format.md, "render").
    // Above 1 the renderer keeps a color and a depth per sample for the whole
    // image, and one 64x64 tile's per thread (12 bytes a sample,
    // memory_needed), and resolves each tile into the framebuffer as a
    // batch finishes with it.
    int samples = 1;
};

// Owns a framebuffer and draws into it, with its own worker threads (created
// with the renderer, joined when it is destroyed). A frame is begin_frame(),
// any number of draw() calls, end_frame().
//
// Thread safety: a Renderer is used from one thread at a time (calls on one
// renderer must not overlap); distinct renderers share nothing and may be
// used from different threads at once.
//
// RASTER_API marks each member rather than the class, so that the private
// Impl (and everything it uses) is not exported along with it.
class Renderer {
public:
    // A width x height pixel framebuffer, both 1 to max_image_side. Throws
    // raster::Error for a size outside the limits, more memory needed than is
    // available (memory_needed; Conventions, Limits), an ISA (asked for in
    // `config` or RASTER_ISA) that is not available, a thread count outside
    // 0 to 256, a RASTER_THREADS that is not a number from 1 to 256, or a
    // sample count other than 1, 2, 4, 8 or 16.
    RASTER_API Renderer(int width, int height, const RendererConfig& config = {});
    RASTER_API ~Renderer();
    // Movable, not copyable. A moved-from renderer may only be destroyed or
    // assigned to.
    RASTER_API Renderer(Renderer&&) noexcept;
    RASTER_API Renderer& operator=(Renderer&&) noexcept;

    // Starts a frame: clears color to `setup.background` and depth to 1,
    // resets stats() and fixes camera, lights and options for the draws that
    // follow. A look-at camera's aspect ratio is width / height; an
    // intrinsics camera's K is in this image's pixels. The camera is not checked:
    // one outside the ranges documented on Camera gives a meaningless,
    // possibly empty image. Calling it while a frame is open discards
    // that frame's draws. With shadowed lights it first draws their maps
    // (FrameSetup::shadow_casters); it throws raster::Error, drawing
    // nothing, for a light check_lights() refuses, a caster with bad indices
    // (out of range, or a count not a multiple of 3), or maps needing more
    // memory than is available.
    RASTER_API void begin_frame(const FrameSetup& setup);
    // Draws a mesh (a Mesh, or a MeshView of arrays kept elsewhere, read in
    // place) with a material and model matrix (object to world space),
    // between begin_frame() and end_frame(). Throws raster::Error, drawing
    // nothing, if no frame is open, the index count is not a multiple of 3,
    // an index is out of range, there are normals but not one per position,
    // or the mesh is past max_draw_vertices or max_draw_triangles.
    // The mesh may be released or changed as soon as draw() returns.
    // `object_id` is what FrameOutputs::object_id holds where the draw is
    // seen; 0 gives the draw's place in the frame plus 1 (1 for the first).
    RASTER_API void draw(const MeshView& mesh, const Material& material, const glm::mat4& model,
                         std::uint32_t object_id = 0);
    // draw() with a surface material (types.hpp): texture maps, vertex
    // colors (MeshView::colors) and alpha (docs/textures.md). Also throws,
    // drawing nothing, if there are texture coordinates or colors but not one per
    // position, or a map has no levels. The maps must stay alive until
    // end_frame() (the material's shared pointers may be dropped after
    // draw(): the frame keeps its own). An alpha_mode blend draw is
    // depth-tested, writes no depth and blends its premultiplied color over
    // what the frame holds at each sample (docs/textures.md,
    // "Transparency"), receiving no shadow; the renderer draws in call
    // order, so blended draws come after the opaque ones, farthest first
    // (draw_scene sorts a scene's so).
    RASTER_API void draw_surface(const MeshView& mesh, const SurfaceMaterial& material, const glm::mat4& model,
                                 std::uint32_t object_id = 0);
    // Finishes every pending draw and closes the frame; framebuffer() holds
    // the frame afterwards. Throws raster::Error if no frame is open.
    RASTER_API void end_frame();

    // The last finished frame (color 0 and depth 1 before the first
    // end_frame()). Mid-frame it also holds the tiles of the batches drawn so
    // far, which worker threads may be writing between the calls of draw():
    // read it after end_frame(), or call framebuffer() again, which waits for
    // them. The reference stays valid while the renderer (or one it was
    // moved into) lives.
    RASTER_API const Framebuffer& framebuffer() const;
    // The last finished frame's outputs (FrameSetup::outputs; all empty before
    // a frame asks for one). The pass writes them in place: they hold the
    // last frame until the next begin_frame(), and its spans stay valid until
    // then (depth at one sample is the framebuffer's own).
    RASTER_API const FrameOutputs& outputs() const;
    // The counts of the current frame, or of the last one after end_frame().
    // Mid-frame, a small draw is counted once its deferred assembly has run
    // (with later draws, or at end_frame() at the latest).
    // They are summed over the threads by each call, so the referenced values
    // are those of the latest call.
    RASTER_API const FrameStats& stats() const;
    // The ISA chosen when the renderer was created (never automatic).
    RASTER_API Isa isa() const;
    // How many threads render, the caller included (>= 1).
    RASTER_API int threads() const;

    // Bytes a renderer of this size and thread count (as RendererConfig::
    // threads, 0 resolved the same way) allocates: framebuffer, render
    // targets and per chunk of the triangle batch its tile offsets up front,
    // and each chunk's set-up triangles on the first frame that uses the
    // chunk. Tile lists grow with use on top of it. Throws raster::Error for
    // what the constructor refuses: a side outside 1 to 16384, threads
    // outside 0 to 256.
    // `samples` as RendererConfig::samples; `outputs`: what the buffers of
    // FrameSetup::outputs add once a frame asks for them (4 bytes a pixel
    // per id, 12 for normals; multisampled, 4 for the center depth a frame
    // with any output keeps and 4 more for depth; the set-up triangles'
    // ids and normals with either).
    RASTER_API static std::uint64_t memory_needed(int width, int height, int threads = 0, int samples = 1,
                                                  OutputRequest outputs = {});
    // The samples per pixel the renderer was created with.
    RASTER_API int samples() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace raster
