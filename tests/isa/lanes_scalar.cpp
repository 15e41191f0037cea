// Lane operations at width 1, compiled with the scalar flags (tests/CMakeLists.txt).
#include <cstdint>

#include "lane_suite.hpp"
#include "pipeline/color.hpp"
#include "simd/scalar.hpp"

namespace raster::test {
namespace lanes_scalar {
#include "lane_suite.inl"
}  // namespace lanes_scalar

void apply_lanes_scalar(LaneOp op, const LaneArgs& args) { lanes_scalar::apply_lanes<1>(op, args); }

}  // namespace raster::test
