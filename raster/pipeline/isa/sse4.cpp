// The SSE4.1 backend: the kernel over width-4 lanes. This file alone is
// compiled with -msse4.1 (raster/CMakeLists.txt), and everything
// it instantiates lives in isa_sse4, so no AVX-encoded copy of a shared inline
// function can reach the other backends. Called only when dispatch has seen
// the ISA on this CPU.
#include <cstdint>
#include <limits>

#include "simd/sse4.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline/setup_lanes.hpp"

namespace raster::pipeline {
namespace isa_sse4 {
#include "pipeline/rasterize.inl"
#include "pipeline/rasterize_samples.inl"
#include "pipeline/rasterize_depth.inl"
#include "pipeline/depth_tile_memory.inl"
#include "pipeline/tile_memory.inl"
#include "pipeline/reach_lanes.inl"
#include "pipeline/light_vertices.inl"
#include "pipeline/transform_lanes.inl"
#include "pipeline/setup_lanes.inl"
}  // namespace isa_sse4

const Backend& sse4_backend() {
    static const Backend backend{Isa::sse4,
                                 &isa_sse4::rasterize_tile_lanes<4>,
                                 &isa_sse4::clear_tile_depth_lanes<4>,
                                 &isa_sse4::store_tile_lanes<4>,
                                 &isa_sse4::rasterize_tile_samples_lanes<4>,
                                 &isa_sse4::resolve_tile_lanes<4>,
                                 &isa_sse4::light_vertices_lanes<4>,
                                 &isa_sse4::transform_project_lanes<4>,
                                 &isa_sse4::sample_texture_lanes<4>,
                                 &isa_sse4::compiled_isa,
                                 &isa_sse4::rasterize_depth_tile_lanes<4>,
                                 &isa_sse4::clear_depth_tile_lanes<4>,
                                 &isa_sse4::store_depth_tile_lanes<4>,
                                 &isa_sse4::setup_group_lanes<4>,
                                 &isa_sse4::reach_box_lanes<4>};
    return backend;
}

}  // namespace raster::pipeline
