// Shadow maps (docs/scene-format.md, version 2, "Shadows"): the light frame
// and projection of a directional or spot light over the scene bounds, the
// depth-only pass that draws an N x N map of linear depth from every caster
// at the start of a frame, and the lookup parameters the lighting equation
// reads (shadow_lookup.hpp).
//
// The pass reuses the colour pass's front end: the backend's vertex
// transform into the light's clip space, clipping (near and far always, the
// guard band beyond the map), setup without culling and binning into 64x64
// tiles; its back end is Backend::rasterize_depth (rasterize_depth.inl),
// threaded over tiles. A texel keeps the least depth over it, which does not
// depend on the order triangles reach it, so the map is bit-identical for
// every thread count, and every ISA evaluates the depth with the same float
// operations (setup.hpp).
//
// Map layout: each tile is drawn into its worker's own 64x64 texels in 8x8
// blocks (the tile targets' layout, render_target.hpp), so the kernel reads
// and writes whole lane groups in a tile that stays in the L1 cache, then
// copied into the map, row-major with a border (shadow_lookup.hpp), the
// layout the lookup reads; texel (i, j) (column i, row j from the top) is
// at shadow_texel().
#pragma once

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "pipeline/bin.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline/setup.hpp"
#include "pipeline/shadow_lookup.hpp"
#include "pipeline/thread_pool.hpp"
#include "pipeline/vertex.hpp"
#include "pipeline/project.hpp"
#include "raster/types.hpp"

namespace raster::pipeline {

// The contract's light frame and projection for `light` over scene bounds of
// center `c` and half-diagonal `r` > 0, without the map.
ShadowLookup shadow_projection(const Light& light, const glm::vec3& c, float r);

// World to the light's OpenGL clip space for `p` (shadow_projection): x and y
// map to the map's s and t as window coordinates do, clip z to [-w, w]
// between near and far, and w = Z for a spot (1 for a directional light).
glm::mat4 shadow_clip_matrix(const ShadowLookup& p);

// Bytes of the maps `lights` ask for (their padded texels as floats, and
// their summaries: ShadowLookup::summary).
std::uint64_t shadow_memory_needed(std::span<const Light> lights);

// The frame's shadow maps, one per shadowed light, reused across frames.
class ShadowMaps {
public:
    ShadowMaps(ThreadPool& pool, const Backend& backend) : pool_(pool), backend_(backend) {}

    // Draws a map for each light with shadow.enabled from `casters` (whose
    // indices the caller has checked); the lights are those of
    // check_lights(). Throws raster::Error if the maps need more than
    // `available` bytes.
    void render(std::span<const Light> lights, std::span<const ShadowCaster> casters, std::uint64_t available);

    // Per light of the last render(): its lookup, or nullptr (no shadow, or
    // empty scene bounds: lit everywhere).
    std::span<const ShadowLookup* const> lookups() const { return lookups_; }

    // The last render()'s totals: triangles that reached the depth
    // rasterizer, texels written, wall-clock milliseconds.
    std::uint64_t triangles() const { return triangles_; }
    std::uint64_t texels() const { return texels_; }
    double milliseconds() const { return milliseconds_; }

    // A map's texels, from allocate_huge (platform.hpp; allocate_map, shadow_map.cpp).
    struct FreeTexels {
        void operator()(float* texels) const { std::free(texels); }
    };
    using MapTexels = std::unique_ptr<float[], FreeTexels>;

private:
    struct Map {
        ShadowLookup lookup;
        MapTexels texels;
        std::size_t capacity = 0;    // floats allocated
        std::vector<float> summary;  // ShadowLookup::summary
    };
    // Input triangles per front-end work item; each chunk is set up and
    // binned by one worker into its own list.
    struct alignas(64) Chunk {
        std::vector<SetupTriangle> triangles;
        std::vector<SurfaceSetup> surfaces;  // a masked caster's, at the same index as triangles
        Bins bins;
        int bins_size = 0;  // the map resolution `bins` is sized for
        std::uint64_t drawn = 0;
    };
    // A front-end work item: triangles [first, last) of one caster.
    struct Range {
        std::size_t caster, first_vertex, first, last;
    };
    struct alignas(64) WorkerCount {
        std::uint64_t texels = 0;
    };

    void draw(Map& map, std::span<const ShadowCaster> casters);

    ThreadPool& pool_;
    const Backend& backend_;
    std::vector<Map> maps_;
    std::vector<const ShadowLookup*> lookups_;
    std::vector<ClipVertex> vertices_;
    std::vector<ProjectedVertex> projected_;
    std::vector<SurfaceDraw> masks_;               // per caster: its alpha test if `mask`
    std::vector<VertexSurface> surface_vertices_;  // a masked caster's, beside vertices_
    std::vector<Range> ranges_;
    std::vector<Chunk> chunks_;
    std::vector<WorkerCount> counts_;
    std::unique_ptr<float[]> tiles_;  // a tile's texels per worker (DepthTileWork::texels)
    std::uint64_t triangles_ = 0, texels_ = 0;
    double milliseconds_ = 0.0;
};

}  // namespace raster::pipeline
