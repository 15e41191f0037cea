// Lane operations at width 16, compiled with the avx512 flags (tests/CMakeLists.txt).
#include <cstdint>

#include "lane_suite.hpp"
#include "pipeline/color.hpp"
#include "simd/avx512.hpp"

namespace raster::test {
namespace lanes_avx512 {
#include "lane_suite.inl"
}  // namespace lanes_avx512

void apply_lanes_avx512(LaneOp op, const LaneArgs& args) { lanes_avx512::apply_lanes<16>(op, args); }

}  // namespace raster::test
