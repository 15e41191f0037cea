// The AVX-512 F/BW/DQ/VL backend: the kernel over width-16 lanes. This file alone is
// compiled with -mavx512f -mavx512bw -mavx512dq -mavx512vl (raster/CMakeLists.txt), and everything
// it instantiates lives in isa_avx512, so no AVX-encoded copy of a shared inline
// function can reach the other backends. Called only when dispatch has seen
// the ISA on this CPU.
#include <cstdint>
#include <limits>

#include "simd/avx512.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline/setup_lanes.hpp"

namespace raster::pipeline {
namespace isa_avx512 {
#include "pipeline/rasterize.inl"
#include "pipeline/rasterize_samples.inl"
#include "pipeline/rasterize_depth.inl"
#include "pipeline/depth_tile_memory.inl"
#include "pipeline/tile_memory.inl"
#include "pipeline/reach_lanes.inl"
#include "pipeline/light_vertices.inl"
#include "pipeline/transform_lanes.inl"
#include "pipeline/setup_lanes.inl"
}  // namespace isa_avx512

const Backend& avx512_backend() {
    static const Backend backend{Isa::avx512,
                                 &isa_avx512::rasterize_tile_lanes<16>,
                                 &isa_avx512::clear_tile_depth_lanes<16>,
                                 &isa_avx512::store_tile_lanes<16>,
                                 &isa_avx512::rasterize_tile_samples_lanes<16>,
                                 &isa_avx512::resolve_tile_lanes<16>,
                                 &isa_avx512::light_vertices_lanes<16>,
                                 &isa_avx512::transform_project_lanes<16>,
                                 &isa_avx512::sample_texture_lanes<16>,
                                 &isa_avx512::compiled_isa,
                                 &isa_avx512::rasterize_depth_tile_lanes<16>,
                                 &isa_avx512::clear_depth_tile_lanes<16>,
                                 &isa_avx512::store_depth_tile_lanes<16>,
                                 &isa_avx512::setup_group_lanes<16>,
                                 &isa_avx512::reach_box_lanes<16>};
    return backend;
}

}  // namespace raster::pipeline
