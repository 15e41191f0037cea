// SIMD lane types, Embree style: vfloat<N>, vint<N> (32-bit) and vbool<N>
// (a per-lane mask) with one interface for every width, so each kernel is
// written once as a template on N and compiled once per ISA.
//
// Interface every width provides (a, b, c: vfloat; i, j: vint; m: vbool):
//   construction from a scalar (broadcast); load(p) / store(p) of N values
//   (unaligned);
//   arithmetic + - * / and unary -, min, max, abs, sqrt (these are IEEE
//   exact, so every width gives the same bits), select(m, a, b);
//   madd(a, b, c) = a * b + c, fused where the ISA has FMA (so it may differ
//   from a separate multiply and add in the last bit: never used for depth);
//   rcp_estimate, rsqrt_estimate (the hardware estimates);
//   rcp, rsqrt, pow, powi(a, unsigned e), exp2, log2: exact at width 1,
//   from math/fast_math.hpp (estimate + Newton step, polynomials, binary
//   powering) at the wider widths;
//   comparisons < <= > >= == returning vbool (false on NaN, as in C++);
//   i + j, i - j, i * j (low 32 bits), i | j, i & j, i << s, i >> s
//   (arithmetic); i >= j, i < j; mulhi16(i, j): each lane's two unsigned
//   16-bit halves multiplied, the high 16 bits of each product in its half
//   (fixed-point weights on 16-bit channels: pipeline/sample.inl);
//   to_float(i), round_to_int(a) (nearest even), truncate_to_int(a) (toward
//   zero; |a| < 2^31), as_int(a) / as_float(i)
//   (the same bits); m & m, m | m, andnot(m, m) (~m1 & m2), any(m), all(m),
//   bits(m) (lane k in bit k);
//   store_masked(p, m, a) and store_masked(p, m, i): writes lanes where m is
//   set (may read and rewrite the others: the caller owns all N);
//   select(m, i, j) on vint too; i.store(p); gather(p, i): p[i] of each
//   lane (a table lookup; the indices in bounds); gather_pairs(p, i, a, b):
//   a = p[2 i], b = p[2 i + 1] of each lane, one 64-bit load a lane (half
//   the loads of two gathers, which is what a gather's cost counts), and
//   its parts: gather_pair_order(p, i, lo, hi), the same 64-bit loads in
//   pair order (the first N/2 lanes' pairs in lo, the others' in hi, each
//   lane's two words side by side; at width 1, lo and hi are the two words),
//   from_pair_order(lo, hi, a, b) that puts them in lane order, and
//   to_pair_order(i, lo, hi), each lane of i twice in pair order (so that
//   lane-wise arithmetic on pairs, such as mulhi16, can take per-lane
//   operands without moving the pairs); and
//   gather_adjacent_pair_order(p, i, lo, hi, next_lo, next_hi), the pairs
//   i and i + 1 of each lane (8 i below 2^32) as gather_pair_order(p, i,
//   lo, hi) and gather_pair_order(p, i + 1, next_lo, next_hi) give them, from
//   one 128-bit load a lane;
//   compress(a, m) and compress(i, m): the lanes where m is set, in lane
//   order, moved to the lowest lanes (the others unspecified);
//   scatter(p, i, j, m): p[i] = j of each lane where m is set, in lane
//   order (a later lane's write wins where two lanes' i are equal);
//   a.stream(p) and i.stream(p): a non-temporal store of all N lanes (past
//   the caches) to p aligned to N * 4 bytes, a plain store at width 1;
//   stream_fence() orders such stores before later ones (sfence);
//   at width 16 only, load_halves(lo, hi) for vfloat and vint: lanes 0-7
//   from lo, 8-15 from hi (two 8-pixel block rows as one image row);
//   at widths 8 and 16, permute(t, i): lane i & (N - 1) of vfloat t in
//   each lane (a table in a register); at 16, permute(lo, hi, i) the same
//   of the 32 lanes of lo then hi; reduce_min(i, m), reduce_max(i, m): the
//   least and greatest lane of vint i where m is set (m not empty); and at
//   widths 8 and 16, reduce_halves(i, m, least, most): the least and the
//   greatest low and high 16-bit halves of those lanes, unsigned, each as
//   (high << 16) | low.
//
// Width 1 (scalar.hpp) is plain C++ and is the reference every wider ISA is
// tested against; widths 4, 8, 16 are sse4.hpp, avx2.hpp, avx512.hpp, each
// included only by translation units compiled for that ISA.
#pragma once

#include <cstdint>

namespace raster::simd {

template <int N>
struct vfloat;
template <int N>
struct vint;
template <int N>
struct vbool;

// scatter where the ISA has no instruction for it (SSE4, AVX2): a store per
// set lane, in lane order.
template <int N>
void scatter_lanes(std::uint32_t* p, vint<N> i, vint<N> a, vbool<N> m) {
    alignas(64) std::int32_t index[N], value[N];
    i.store(index);
    a.store(value);
    for (std::uint32_t set = bits(m); set != 0; set &= set - 1) {
        const int l = __builtin_ctz(set);
        p[index[l]] = std::uint32_t(value[l]);
    }
}

}  // namespace raster::simd
