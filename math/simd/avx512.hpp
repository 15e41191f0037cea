// Width-16 lanes on AVX-512 F/BW/DQ/VL (lanes.hpp's interface); masks are
// __mmask16 registers. Include only from a translation unit compiled with
// -mavx512f -mavx512bw -mavx512dq -mavx512vl (pipeline/isa/avx512.cpp, its tests).
// Section order, shared by every width: vbool, vfloat, vint, conversions.
#pragma once

#include <cstdint>
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_*() values that
// -Wuninitialized reports at every use (GCC bug 105593, fixed in GCC 13).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#else
#include <immintrin.h>
#endif

#include "simd/lanes.hpp"

namespace raster::simd {

template <>
struct vbool<16> {
    __mmask16 v;  // lane k in bit k
    vbool() = default;
    vbool(__mmask16 m) : v(m) {}
    vbool(bool b) : v(b ? __mmask16(0xffff) : __mmask16(0)) {}
    friend vbool operator&(vbool a, vbool b) { return _kand_mask16(a.v, b.v); }
    friend vbool operator|(vbool a, vbool b) { return _kor_mask16(a.v, b.v); }
    friend vbool andnot(vbool a, vbool b) { return _kandn_mask16(a.v, b.v); }
    friend bool any(vbool a) { return a.v != 0; }
    friend bool all(vbool a) { return a.v == 0xffff; }
    friend std::uint32_t bits(vbool a) { return a.v; }
};

template <>
struct vfloat<16> {
    static constexpr int width = 16;
    __m512 v;
    vfloat() = default;
    vfloat(__m512 x) : v(x) {}
    vfloat(float f) : v(_mm512_set1_ps(f)) {}
    static vfloat load(const float* p) { return _mm512_loadu_ps(p); }
    void store(float* p) const { _mm512_storeu_ps(p, v); }
    void stream(float* p) const { _mm512_stream_ps(p, v); }
    static vfloat load_halves(const float* lo, const float* hi) {
        return _mm512_insertf32x8(_mm512_zextps256_ps512(_mm256_loadu_ps(lo)), _mm256_loadu_ps(hi), 1);
    }

    friend vfloat operator+(vfloat a, vfloat b) { return _mm512_add_ps(a.v, b.v); }
    friend vfloat operator-(vfloat a, vfloat b) { return _mm512_sub_ps(a.v, b.v); }
    friend vfloat operator*(vfloat a, vfloat b) { return _mm512_mul_ps(a.v, b.v); }
    friend vfloat operator/(vfloat a, vfloat b) { return _mm512_div_ps(a.v, b.v); }
    friend vfloat operator-(vfloat a) {
        return _mm512_castsi512_ps(
            _mm512_xor_si512(_mm512_castps_si512(a.v), _mm512_set1_epi32(std::int32_t(0x80000000u))));
    }
    vfloat& operator+=(vfloat b) {
        v = _mm512_add_ps(v, b.v);
        return *this;
    }
    vfloat& operator*=(vfloat b) {
        v = _mm512_mul_ps(v, b.v);
        return *this;
    }
    // Ordered, quiet predicates: false when either side is NaN, as in C++.
    friend vbool<16> operator<(vfloat a, vfloat b) { return _mm512_cmp_ps_mask(a.v, b.v, _CMP_LT_OQ); }
    friend vbool<16> operator<=(vfloat a, vfloat b) { return _mm512_cmp_ps_mask(a.v, b.v, _CMP_LE_OQ); }
    friend vbool<16> operator>(vfloat a, vfloat b) { return _mm512_cmp_ps_mask(a.v, b.v, _CMP_GT_OQ); }
    friend vbool<16> operator>=(vfloat a, vfloat b) { return _mm512_cmp_ps_mask(a.v, b.v, _CMP_GE_OQ); }
    friend vbool<16> operator==(vfloat a, vfloat b) { return _mm512_cmp_ps_mask(a.v, b.v, _CMP_EQ_OQ); }
    // vminps(a, b) is a < b ? a : b (and maxps a > b ? a : b): the second
    // operand on NaN, as the scalar reference defines min and max.
    friend vfloat min(vfloat a, vfloat b) { return _mm512_min_ps(a.v, b.v); }
    friend vfloat max(vfloat a, vfloat b) { return _mm512_max_ps(a.v, b.v); }
    friend vfloat abs(vfloat a) { return _mm512_abs_ps(a.v); }
    friend vfloat sqrt(vfloat a) { return _mm512_sqrt_ps(a.v); }
    // Fused: a * b + c rounded once.
    friend vfloat madd(vfloat a, vfloat b, vfloat c) { return _mm512_fmadd_ps(a.v, b.v, c.v); }
    // Relative error <= 2^-14 (Intel SDM, VRCP14PS / VRSQRT14PS).
    friend vfloat rcp_estimate(vfloat a) { return _mm512_rcp14_ps(a.v); }
    friend vfloat rsqrt_estimate(vfloat a) { return _mm512_rsqrt14_ps(a.v); }
    friend vfloat select(vbool<16> m, vfloat a, vfloat b) { return _mm512_mask_blend_ps(m.v, b.v, a.v); }
    friend void store_masked(float* p, vbool<16> m, vfloat a) { _mm512_mask_storeu_ps(p, m.v, a.v); }
};

template <>
struct vint<16> {
    static constexpr int width = 16;
    __m512i v;
    vint() = default;
    vint(__m512i x) : v(x) {}
    vint(std::int32_t i) : v(_mm512_set1_epi32(i)) {}
    static vint load(const std::int32_t* p) { return _mm512_loadu_si512(p); }
    void store(std::int32_t* p) const { _mm512_storeu_si512(p, v); }
    void stream(std::int32_t* p) const { _mm512_stream_si512(reinterpret_cast<__m512i*>(p), v); }
    static vint load_halves(const std::int32_t* lo, const std::int32_t* hi) {
        return _mm512_inserti64x4(_mm512_zextsi256_si512(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(lo))),
                                  _mm256_loadu_si256(reinterpret_cast<const __m256i*>(hi)), 1);
    }

    friend vint operator+(vint a, vint b) { return _mm512_add_epi32(a.v, b.v); }
    friend vint operator-(vint a, vint b) { return _mm512_sub_epi32(a.v, b.v); }
    friend vint operator*(vint a, vint b) { return _mm512_mullo_epi32(a.v, b.v); }
    friend vint operator|(vint a, vint b) { return _mm512_or_si512(a.v, b.v); }
    friend vint operator&(vint a, vint b) { return _mm512_and_si512(a.v, b.v); }
    friend vint operator<<(vint a, int s) { return _mm512_sll_epi32(a.v, _mm_cvtsi32_si128(s)); }
    friend vint operator>>(vint a, int s) { return _mm512_sra_epi32(a.v, _mm_cvtsi32_si128(s)); }
    friend vbool<16> operator>=(vint a, vint b) { return _mm512_cmpge_epi32_mask(a.v, b.v); }
    friend vbool<16> operator<(vint a, vint b) { return _mm512_cmplt_epi32_mask(a.v, b.v); }
    friend vint mulhi16(vint a, vint b) { return _mm512_mulhi_epu16(a.v, b.v); }
    friend vfloat<16> to_float(vint a) { return _mm512_cvtepi32_ps(a.v); }
    friend void store_masked(std::uint32_t* p, vbool<16> m, vint a) { _mm512_mask_storeu_epi32(p, m.v, a.v); }
    friend vint select(vbool<16> m, vint a, vint b) { return _mm512_mask_blend_epi32(m.v, b.v, a.v); }
};

inline void stream_fence() { _mm_sfence(); }

// Round to nearest, ties to even (vcvtps2dq under the default MXCSR).
inline vint<16> round_to_int(vfloat<16> a) { return _mm512_cvtps_epi32(a.v); }
inline vint<16> truncate_to_int(vfloat<16> a) { return _mm512_cvttps_epi32(a.v); }
inline vint<16> as_int(vfloat<16> a) { return _mm512_castps_si512(a.v); }
inline vfloat<16> as_float(vint<16> a) { return _mm512_castsi512_ps(a.v); }
inline vint<16> gather(const std::int32_t* p, vint<16> i) { return _mm512_i32gather_epi32(i.v, p, 4); }
inline void gather_pair_order(const std::int32_t* p, vint<16> i, vint<16>& lo, vint<16>& hi) {
    lo = _mm512_i32gather_epi64(_mm512_castsi512_si256(i.v), p, 8);
    hi = _mm512_i32gather_epi64(_mm512_extracti64x4_epi64(i.v, 1), p, 8);
}
// Lanes 2 k and 2 k + 1 in 128-bit part k of the two vectors the unpacks
// interleave, so the even and odd lanes' pairs alternate as in pair order.
inline void gather_adjacent_pair_order(const std::int32_t* p, vint<16> i, vint<16>& lo, vint<16>& hi, vint<16>& next_lo,
                                       vint<16>& next_hi) {
    // Byte offsets, below 2^32: a zero-extended word each.
    alignas(64) std::uint32_t offset[16];
    (i << 3).store(reinterpret_cast<std::int32_t*>(offset));
    const char* bytes = reinterpret_cast<const char*>(p);
    const auto two = [&](int k) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(bytes + offset[k])); };
    const auto join = [&](int a) {
        __m512i v = _mm512_castsi128_si512(two(a));
        v = _mm512_inserti32x4(v, two(a + 2), 1);
        v = _mm512_inserti32x4(v, two(a + 4), 2);
        return _mm512_inserti32x4(v, two(a + 6), 3);
    };
    const __m512i even_lo = join(0), odd_lo = join(1), even_hi = join(8), odd_hi = join(9);
    lo = _mm512_unpacklo_epi64(even_lo, odd_lo);
    next_lo = _mm512_unpackhi_epi64(even_lo, odd_lo);
    hi = _mm512_unpacklo_epi64(even_hi, odd_hi);
    next_hi = _mm512_unpackhi_epi64(even_hi, odd_hi);
}
inline void to_pair_order(vint<16> i, vint<16>& lo, vint<16>& hi) {
    lo = _mm512_permutexvar_epi32(_mm512_setr_epi32(0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7), i.v);
    hi = _mm512_permutexvar_epi32(_mm512_setr_epi32(8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13, 14, 14, 15, 15), i.v);
}
inline void from_pair_order(vint<16> lo, vint<16> hi, vint<16>& first, vint<16>& second) {
    // The even 32-bit words of lo then hi, and the odd ones.
    const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
    first = _mm512_permutex2var_epi32(lo.v, even, hi.v);
    second = _mm512_permutex2var_epi32(lo.v, _mm512_add_epi32(even, _mm512_set1_epi32(1)), hi.v);
}
inline void gather_pairs(const std::int32_t* p, vint<16> i, vint<16>& first, vint<16>& second) {
    vint<16> lo, hi;
    gather_pair_order(p, i, lo, hi);
    from_pair_order(lo, hi, first, second);
}
inline vfloat<16> compress(vfloat<16> a, vbool<16> m) { return _mm512_maskz_compress_ps(m.v, a.v); }
inline vint<16> compress(vint<16> a, vbool<16> m) { return _mm512_maskz_compress_epi32(m.v, a.v); }
// Overlapping lanes are written in lane order (Intel SDM, VPSCATTERDD).
inline void scatter(std::uint32_t* p, vint<16> i, vint<16> a, vbool<16> m) {
    _mm512_mask_i32scatter_epi32(p, m.v, i.v, a.v, 4);
}
inline vfloat<16> permute(vfloat<16> t, vint<16> i) { return _mm512_permutexvar_ps(i.v, t.v); }
inline vfloat<16> permute(vfloat<16> lo, vfloat<16> hi, vint<16> i) { return _mm512_permutex2var_ps(lo.v, i.v, hi.v); }
inline std::int32_t reduce_min(vint<16> a, vbool<16> m) { return _mm512_mask_reduce_min_epi32(m.v, a.v); }
inline std::int32_t reduce_max(vint<16> a, vbool<16> m) { return _mm512_mask_reduce_max_epi32(m.v, a.v); }
// The least and the greatest low half and high half of the lanes of `m`
// as unsigned 16-bit numbers (m not empty), each pair as (high << 16) |
// low: the minima of a and of ~a (whose least halves are the greatest of
// a's, complemented) reduced side by side, four reductions in the steps of
// one.
inline void reduce_halves(vint<16> a, vbool<16> m, std::uint32_t& least, std::uint32_t& most) {
    const __m512i none = _mm512_set1_epi32(-1);
    const __m512i low = _mm512_mask_mov_epi32(none, m.v, a.v);
    const __m512i high = _mm512_mask_mov_epi32(none, m.v, _mm512_xor_si512(a.v, none));
    // Each one's 256-bit halves, low's minima in the lower half, high's above.
    __m512i v = _mm512_min_epu16(_mm512_shuffle_i64x2(low, high, 0x44), _mm512_shuffle_i64x2(low, high, 0xee));
    v = _mm512_min_epu16(v, _mm512_shuffle_i64x2(v, v, 0xb1));
    v = _mm512_min_epu16(v, _mm512_shuffle_epi32(v, _MM_PERM_BADC));
    v = _mm512_min_epu16(v, _mm512_shuffle_epi32(v, _MM_PERM_CDAB));
    least = std::uint32_t(_mm_cvtsi128_si32(_mm512_castsi512_si128(v)));
    most = ~std::uint32_t(_mm_cvtsi128_si32(_mm512_extracti32x4_epi32(v, 2)));
}

}  // namespace raster::simd

#include "fast_math.hpp"
