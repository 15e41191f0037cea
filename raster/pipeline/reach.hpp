// The batch's reach bound (Batch::find_reach): the box of the corners of
// the triangles of a run of input triangles that setup may keep, computed
// over lanes (reach_lanes.inl, one copy per SIMD backend) without setting
// any of them up.
#pragma once

#include <cstdint>
#include <limits>

#include "pipeline/project.hpp"
#include "raster/types.hpp"

namespace raster::pipeline {

// Window positions, 1/256 pixel, inclusive; x0 > x1 when setup keeps none of
// the triangles, the whole plane when one may reach any tile (reach_whole).
struct ReachBox {
    std::int32_t x0, y0, x1, y1;
};
inline constexpr ReachBox reach_whole{
    std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::min(),
    std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::max()};

// The box of input triangles [0, count) of `indices` (three each, in range
// of `projected`), count <= reach_piece: the corners of those no frustum
// plane rejects whole and that culled_by_facing (setup.hpp) keeps under
// `cull`; the whole plane if a plane cuts one, or a corner has no window
// position or is not finite. Conservative: it holds every corner of every
// triangle setup keeps, and may hold more (a triangle too large for the
// lanes' 32-bit area is kept whatever its facing).
inline constexpr int reach_piece = 64;
using ReachBoxLanes = ReachBox (*)(const ProjectedVertex* projected, const std::uint32_t* indices, int count,
                                   Cull cull);

}  // namespace raster::pipeline
