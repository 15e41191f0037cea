// Lane operations at width 4, compiled with the sse4 flags (tests/CMakeLists.txt).
#include <cstdint>

#include "lane_suite.hpp"
#include "pipeline/color.hpp"
#include "simd/sse4.hpp"

namespace raster::test {
namespace lanes_sse4 {
#include "lane_suite.inl"
}  // namespace lanes_sse4

void apply_lanes_sse4(LaneOp op, const LaneArgs& args) { lanes_sse4::apply_lanes<4>(op, args); }

}  // namespace raster::test
