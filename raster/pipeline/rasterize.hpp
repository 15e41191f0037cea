// Stages 4b and 5, the back end: z-buffered rasterization and fragment
// shading of one tile. The kernel is written once (rasterize.inl over the
// lane types of math/simd/lanes.hpp, shading in shade.inl) and compiled once
// per ISA in pipeline/isa/; a Backend is one such compilation.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>
#include <utility>

#include "pipeline/color.hpp"
#include "pipeline/lighting.hpp"
#include "pipeline/output_planes.hpp"
#include "pipeline/project.hpp"
#include "pipeline/reach.hpp"
#include "pipeline/render_target.hpp"
#include "pipeline/setup.hpp"
#include "pipeline/setup_lanes.hpp"
#include "pipeline/vertex.hpp"
#include "raster/isa.hpp"

namespace raster::pipeline {

// A surface draw's maps and alpha (docs/textures.md): a null map is white.
// The textures live until the frame's end (Batch keeps them).
struct SurfaceDraw {
    const Texture* diffuse_map = nullptr;
    const Texture* specular_map = nullptr;
    const Texture* emission_map = nullptr;
    const Texture* alpha_map = nullptr;  // its red channel multiplies alpha
    float alpha = 1.0f;
    bool mask = false;  // alpha_mode mask: fragments with alpha < alpha_cutoff are discarded
    float alpha_cutoff = 0.5f;
    // The mesh has no vertex colors (every vertex white), so the color is
    // the same for every fragment: shade_queue.inl queues none.
    bool white = false;
};

// What the fragment stage needs of the draw a triangle came from. A
// surface draw (one with texture coordinates and maps, vertex colors, an
// alpha test or blending) takes the fragment stage's surface path, whose
// triangles have a SurfaceSetup beside them; every other draw takes the
// plain one.
struct DrawRecord {
    ShadeParams shade;
    Shading shading = Shading::phong;
    bool srgb = false;
    bool surface = false;
    // alpha_mode blend (a surface draw): depth-tested, no depth write, its
    // premultiplied color over what the target holds (docs/textures.md,
    // "Transparency"). The property that marks a draw as transparent to
    // every stage that must leave such draws out (shadows, id buffers).
    bool blend = false;
    SurfaceDraw maps{};
    std::uint32_t object_id = 0;  // FrameOutputs::object_id
    // Whether the frame's extra outputs see the draw (false leaves it out of
    // them all, center depth included: for blended draws).
    bool outputs = true;
};

// What a multisampled tile's resolve needs of the background: its linear
// RGB premultiplied by its alpha, in 16-bit unorm units (as the samples'
// colors), its alpha, and its packed form (pack_color with the alpha).
struct ResolveBackground {
    float r, g, b;
    float alpha;
    std::uint32_t packed;
    bool srgb;  // RenderOptions::srgb of the frame
};

struct TileWork {
    int x0, y0, x1, y1;  // pixel rectangle [x0, x1) x [y0, y1), 8-aligned origin, inside the image
    int width, height;   // image size
    std::span<const std::uint32_t> triangles;  // indices into `setup`, in submission order
    const SetupTriangle* setup;
    const DrawRecord* draws;
    std::span<const ShadeLight> lights;  // the frame's, which each DrawRecord's shade indexes
    RenderTarget* target;                // holds (at least) the tile's pixels
    // The tile's samples when the frame is multisampled (then `target` is
    // not used), else null.
    const SampleTile* samples = nullptr;
    const SurfaceSetup* surface = nullptr;  // setup's surface attributes, at the same index (surface draws only)
    // The frame's background, which a blend draw blends over where no
    // opaque triangle drew (its pixels' colors are not cleared).
    const ResolveBackground* background = nullptr;
    // A frame with extra outputs: where they go, and (with triangle ids or
    // normals) setup's OutputSetup at the same index; else both null.
    const OutputPlanes* outputs = nullptr;
    const OutputSetup* output_setup = nullptr;
};

// One tile of a shadow map (shadow_map.hpp) for the depth-only kernel
// (rasterize_depth.inl).
struct DepthTileWork {
    int x0, y0, x1, y1;                        // texel rectangle [x0, x1) x [y0, y1), 8-aligned origin, inside the map
    int size;                                  // the map's resolution N
    int blocks_x;                              // 8x8 blocks per row of `texels`
    std::span<const std::uint32_t> triangles;  // indices into `setup`
    const SetupTriangle* setup;
    // The rectangle's texels in 8x8 blocks (row-major within a block, blocks
    // row-major), block (0, 0) at (x0, y0), as a tile target lays out pixels.
    float* texels;
    // Spot: depth is (1 / (1/w) - near) / (far - near), 1/w interpolated
    // (w = Z); directional: the depth plane, which is linear already.
    bool perspective;
    float near, range;  // range = far - near
    // A masked caster's triangles (ShadowCaster::material with alpha_mode
    // mask): its alpha test, and `setup`'s SurfaceSetup at the same index;
    // both null for a plain caster's.
    const SurfaceDraw* mask = nullptr;
    const SurfaceSetup* surface = nullptr;
};

// The map a drawn DepthTileWork is copied into (depth_tile_memory.inl):
// texel (0, 0) (shadow_texel layout) and its summary (ShadowLookup).
struct DepthMapView {
    float* texels;
    int stride;
    float* summary;
    int summary_columns;  // shadow_summary_columns(N)
};

// Where to sample a texture, as the fragment stage has it: the texture
// coordinates and their quad derivatives (sample.inl).
struct TexturePoint {
    float u, v;
    float du_dx, dv_dx, du_dy, dv_dy;
};

struct Backend {
    Isa isa;  // what dispatch chose this backend as
    // Rasterizes and shades every triangle of the tile; returns how many
    // fragments passed the depth test.
    std::uint64_t (*rasterize_tile)(const TileWork& work);
    // The tile target's passes over memory (tile_memory.inl): clearing its
    // depth before the tile's first batch, and writing the drawn tile into
    // the framebuffer after each batch, its depth only if `keep_depth`,
    // which leaves the target's depth cleared.
    void (*clear_tile_depth)(RenderTarget& tile);
    void (*store_tile)(RenderTarget& tile, Framebuffer& fb, std::uint32_t background, bool keep_depth);
    // The same for a multisampled frame (rasterize_samples.inl,
    // tile_memory.inl): drawing a tile of the SampleBuffer (TileWork::
    // samples), which clears the blocks it reaches first in the frame, and
    // resolving the blocks it touched into the framebuffer after each batch,
    // and, with `keep`, streaming their samples to that tile (SampleBuffer).
    std::uint64_t (*rasterize_tile_samples)(const TileWork& work);
    void (*resolve_tile)(const SampleTile& tile, Framebuffer& fb, const ResolveBackground& background, bool keep_depth,
                         const SampleTile* keep);
    // Gouraud vertex lighting (vertex.hpp): the scalar backend's is the
    // reference, light_vertices; the others light a lane-set of vertices
    // at a time (light_vertices.inl).
    LightVertices light_vertices;
    // Vertex transform and projection (project.hpp): the scalar backend's is
    // the reference, transform_project_vertices; the others transform a
    // lane-set of vertices at a time (transform_lanes.inl).
    TransformProject transform_project;
    // The fragment stage's texture sampling (sample.inl) of `texture` at
    // each point into out[i] (as long as points), linear RGBA: for tests.
    void (*sample_texture)(const Texture& texture, std::span<const TexturePoint> points, std::span<glm::vec4> out);
    // The ISA the kernel was compiled for, read from the compiler's macros
    // inside the kernel's own translation unit (rasterize.inl); it must equal
    // `isa` (tests/test_dispatch.cpp), else the kernel was built with the
    // wrong flags or the linker merged its functions with another ISA's.
    Isa (*compiled_isa)();
    // The depth-only pass of shadow maps: every triangle of the tile into the
    // map, least depth kept, no attribute, shading or color (rasterize_depth.inl).
    // Returns how many texels it wrote.
    std::uint64_t (*rasterize_depth)(const DepthTileWork& work);
    // Its tile's passes over memory (depth_tile_memory.inl): the work's
    // texels to 1 before its first triangle, and the drawn tile (or, if no
    // triangle reached it, `drawn` false, 1s) into the map and its summary.
    void (*clear_depth_tile)(const DepthTileWork& work);
    void (*store_depth_tile)(const DepthTileWork& work, bool drawn, const DepthMapView& map);
    // Culling and setup of a group of input triangles over lanes
    // (setup_lanes.inl); null in the scalar backend, whose assembly is the
    // reference, one triangle at a time (assemble.cpp).
    SetupGroupLanes setup_group;
    // The batch's reach bound of a piece of input triangles (reach_lanes.inl;
    // the scalar backend's at width 1).
    ReachBoxLanes reach_box;
};

const Backend& scalar_backend();
// pipeline/isa/{sse4,avx2,avx512}.cpp, present when RASTER_SIMD is on. Call
// only where the CPU has the ISA (backend_for checks).
const Backend& sse4_backend();
const Backend& avx2_backend();
const Backend& avx512_backend();

// The backend for `requested` (pipeline/dispatch.cpp): Isa::automatic means
// RASTER_ISA from the environment if set, else the widest ISA this CPU and
// build have. Throws raster::Error if the ISA is missing from either.
const Backend& backend_for(Isa requested);

// Position of lane k of a block, row-major within the 8x8 block, and k.
struct BlockLanes {
    alignas(64) std::int32_t x[block_pixels];
    alignas(64) std::int32_t y[block_pixels];
    alignas(64) std::int32_t index[block_pixels];
};
inline constexpr BlockLanes block_lanes = [] {
    BlockLanes l{};
    for (int k = 0; k < block_pixels; ++k) {
        l.x[k] = k % block_size;
        l.y[k] = k / block_size;
        l.index[k] = k;
    }
    return l;
}();

}  // namespace raster::pipeline
