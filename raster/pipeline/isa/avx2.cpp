// The AVX2 + FMA backend: the kernel over width-8 lanes. This file alone is
// compiled with -mavx2 -mfma (raster/CMakeLists.txt), and everything
// it instantiates lives in isa_avx2, so no AVX-encoded copy of a shared inline
// function can reach the other backends. Called only when dispatch has seen
// the ISA on this CPU.
#include <cstdint>
#include <limits>

#include "simd/avx2.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline/setup_lanes.hpp"

namespace raster::pipeline {
namespace isa_avx2 {
#include "pipeline/rasterize.inl"
#include "pipeline/rasterize_samples.inl"
#include "pipeline/rasterize_depth.inl"
#include "pipeline/depth_tile_memory.inl"
#include "pipeline/tile_memory.inl"
#include "pipeline/reach_lanes.inl"
#include "pipeline/light_vertices.inl"
#include "pipeline/transform_lanes.inl"
#include "pipeline/setup_lanes.inl"
}  // namespace isa_avx2

const Backend& avx2_backend() {
    static const Backend backend{Isa::avx2,
                                 &isa_avx2::rasterize_tile_lanes<8>,
                                 &isa_avx2::clear_tile_depth_lanes<8>,
                                 &isa_avx2::store_tile_lanes<8>,
                                 &isa_avx2::rasterize_tile_samples_lanes<8>,
                                 &isa_avx2::resolve_tile_lanes<8>,
                                 &isa_avx2::light_vertices_lanes<8>,
                                 &isa_avx2::transform_project_lanes<8>,
                                 &isa_avx2::sample_texture_lanes<8>,
                                 &isa_avx2::compiled_isa,
                                 &isa_avx2::rasterize_depth_tile_lanes<8>,
                                 &isa_avx2::clear_depth_tile_lanes<8>,
                                 &isa_avx2::store_depth_tile_lanes<8>,
                                 &isa_avx2::setup_group_lanes<8>,
                                 &isa_avx2::reach_box_lanes<8>};
    return backend;
}

}  // namespace raster::pipeline
