// The scalar backend: the kernel over width-1 lanes, plain C++. It is the
// reference the SIMD backends are tested against, and the fallback.
#include <cstdint>

#include "simd/scalar.hpp"
#include "pipeline/rasterize.hpp"

namespace raster::pipeline {
namespace isa_scalar {
#include "pipeline/rasterize.inl"
#include "pipeline/rasterize_samples.inl"
#include "pipeline/rasterize_depth.inl"
#include "pipeline/depth_tile_memory.inl"
#include "pipeline/tile_memory.inl"
#include "pipeline/reach_lanes.inl"
}  // namespace isa_scalar

const Backend& scalar_backend() {
    static const Backend backend{Isa::scalar,
                                 &isa_scalar::rasterize_tile_lanes<1>,
                                 &isa_scalar::clear_tile_depth_lanes<1>,
                                 &isa_scalar::store_tile_lanes<1>,
                                 &isa_scalar::rasterize_tile_samples_lanes<1>,
                                 &isa_scalar::resolve_tile_lanes<1>,
                                 &light_vertices,
                                 &transform_project_vertices,
                                 &isa_scalar::sample_texture_lanes<1>,
                                 &isa_scalar::compiled_isa,
                                 &isa_scalar::rasterize_depth_tile_lanes<1>,
                                 &isa_scalar::clear_depth_tile_lanes<1>,
                                 &isa_scalar::store_depth_tile_lanes<1>,
                                 nullptr,
                                 &isa_scalar::reach_box_lanes<1>};
    return backend;
}

}  // namespace raster::pipeline
