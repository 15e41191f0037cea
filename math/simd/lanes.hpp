// SIMD lane types, Embree style: vfloat<N>, vint<N> (32-bit) and vbool<N>
// (a per-lane mask) with one interface for every width, so each kernel is
// written once as a template on N and compiled once per ISA.
//
// Interface every width provides (a, b: vfloat; i, j: vint; m: vbool):
//   construction from a scalar (broadcast); load(p) / store(p) of N values;
//   arithmetic + - * / and unary -, min, max, abs, sqrt, rcp, rsqrt, select(m, a, b);
//   comparisons returning vbool; i + j, i - j, i * j (low 32 bits), i | j, i & j;
//   to_float(i), round_to_int(a) (nearest even); m & m, m | m, andnot(m, m),
//   any(m), all(m), bits(m) (lane k in bit k);
//   store_masked(p, m, a) and store_masked(p, m, i): writes lanes where m is set.
//
// Width 1 (this file's companion scalar.hpp) is plain C++ and is the
// reference every wider ISA is tested against.
#pragma once

namespace raster::simd {

template <int N> struct vfloat;
template <int N> struct vint;
template <int N> struct vbool;

}  // namespace raster::simd
