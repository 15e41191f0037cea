// The lane-operation test harness: each width's lane types are exercised by
// apply_lanes<N> (lane_suite.inl), compiled once per ISA in tests/isa/ with
// that ISA's flags and inside its own namespace, and reached through the
// plain function pointers below, so test_lanes.cpp (built for the baseline
// ISA) can compare every width with the scalar reference.
#pragma once

#include <cstdint>

namespace raster::test {

enum class LaneOp {
    add,
    sub,
    mul,
    div,
    neg,
    min,
    max,
    abs,
    sqrt,
    madd,
    select,
    store_masked,
    rcp_estimate,
    rsqrt_estimate,
    rcp,
    rsqrt,
    exp2,
    log2,
    pow,
    powi,
    lt,
    le,
    gt,
    ge,
    eq,
    mask_and,
    mask_or,
    mask_andnot,
    reductions,
    iadd,
    isub,
    imul,
    ior,
    iand,
    shl,
    sra,
    ige,
    ilt,
    istore_masked,
    to_float,
    round_to_int,
    as_int,
    as_float,
    iselect,
    istore,
    stream,
    istream,
    load_halves,
    mulhi16,
    gather,
    gather_pairs_first,
    gather_pairs_second,
    pair_order_first,
    pair_order_second,
    adjacent_pairs_first,
    adjacent_pairs_second,
    srgb_encode8,
    compress,
    scatter,
};

// n lanes of inputs (n a multiple of 16) and outputs; a mask result is
// stored as 0 or 1 per lane in i_out. `reductions` writes any, all and bits
// of a < b for lane group g (N lanes) to i_out[3g], [3g + 1], [3g + 2].
// `powi` raises a to the exponent i[k] of its lane group's first lane k.
// `stream` and `istream` stream a or i into an aligned buffer, then copy it
// out. `load_halves` (width 16 only; nothing elsewhere) writes
// load_halves(a + k, b + k) to f_out and load_halves(i + k, j + k) to i_out.
// `gather` looks i up in j, masked to [0, n) (n a power of two here), and
// `gather_pairs_first` / `_second` the pair i of j masked to [0, n / 2);
// `pair_order_first` / `_second` the same pair's words times i (mulhi16),
// multiplied in pair order (to_pair_order) and then put in lane order;
// `adjacent_pairs_first` / `_second` the pairs i and i + 1 of j (i masked
// to [0, n / 4)) read at once (gather_adjacent_pair_order), the first
// pair's words or the second's put in lane order, as first - 7 second;
// `srgb_encode8` encodes a, in [0, 1] (pipeline/color.hpp).
// `compress` writes compress(i, a < b) to i_out and compress(a, a < b) to
// f_out; `scatter` fills i_out with -1, then scatters i where a < b to the
// lane group's lanes j masked to [0, N).
struct LaneArgs {
    const float *a, *b, *c;
    const std::int32_t *i, *j;
    float* f_out;
    std::int32_t* i_out;
    int n;
};

using LaneApply = void (*)(LaneOp op, const LaneArgs& args);

void apply_lanes_scalar(LaneOp op, const LaneArgs& args);
void apply_lanes_sse4(LaneOp op, const LaneArgs& args);
void apply_lanes_avx2(LaneOp op, const LaneArgs& args);
void apply_lanes_avx512(LaneOp op, const LaneArgs& args);

}  // namespace raster::test
