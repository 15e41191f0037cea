// Lane operations at width 8, compiled with the avx2 flags (tests/CMakeLists.txt).
#include <cstdint>

#include "lane_suite.hpp"
#include "pipeline/color.hpp"
#include "simd/avx2.hpp"

namespace raster::test {
namespace lanes_avx2 {
#include "lane_suite.inl"
}  // namespace lanes_avx2

void apply_lanes_avx2(LaneOp op, const LaneArgs& args) { lanes_avx2::apply_lanes<8>(op, args); }

}  // namespace raster::test
