// Width-8 lanes on AVX2 + FMA (lanes.hpp's interface). Include only from a
// translation unit compiled with -mavx2 -mfma (pipeline/isa/avx2.cpp, its tests).
// Section order, shared by every width: vbool, vfloat, vint, conversions.
#pragma once

#include <cstdint>
#include <immintrin.h>

#include "simd/lanes.hpp"

namespace raster::simd {

template <>
struct vbool<8> {
    __m256 v;  // all ones or all zeros per lane
    vbool() = default;
    vbool(__m256 m) : v(m) {}
    vbool(bool b) : v(_mm256_castsi256_ps(_mm256_set1_epi32(b ? -1 : 0))) {}
    friend vbool operator&(vbool a, vbool b) { return _mm256_and_ps(a.v, b.v); }
    friend vbool operator|(vbool a, vbool b) { return _mm256_or_ps(a.v, b.v); }
    friend vbool andnot(vbool a, vbool b) { return _mm256_andnot_ps(a.v, b.v); }
    friend bool any(vbool a) { return _mm256_movemask_ps(a.v) != 0; }
    friend bool all(vbool a) { return _mm256_movemask_ps(a.v) == 0xff; }
    friend std::uint32_t bits(vbool a) { return std::uint32_t(_mm256_movemask_ps(a.v)); }
};

template <>
struct vfloat<8> {
    static constexpr int width = 8;
    __m256 v;
    vfloat() = default;
    vfloat(__m256 x) : v(x) {}
    vfloat(float f) : v(_mm256_set1_ps(f)) {}
    static vfloat load(const float* p) { return _mm256_loadu_ps(p); }
    void store(float* p) const { _mm256_storeu_ps(p, v); }
    void stream(float* p) const { _mm256_stream_ps(p, v); }

    friend vfloat operator+(vfloat a, vfloat b) { return _mm256_add_ps(a.v, b.v); }
    friend vfloat operator-(vfloat a, vfloat b) { return _mm256_sub_ps(a.v, b.v); }
    friend vfloat operator*(vfloat a, vfloat b) { return _mm256_mul_ps(a.v, b.v); }
    friend vfloat operator/(vfloat a, vfloat b) { return _mm256_div_ps(a.v, b.v); }
    friend vfloat operator-(vfloat a) { return _mm256_xor_ps(a.v, _mm256_set1_ps(-0.0f)); }
    vfloat& operator+=(vfloat b) {
        v = _mm256_add_ps(v, b.v);
        return *this;
    }
    vfloat& operator*=(vfloat b) {
        v = _mm256_mul_ps(v, b.v);
        return *this;
    }
    // Ordered, quiet predicates: false when either side is NaN, as in C++.
    friend vbool<8> operator<(vfloat a, vfloat b) { return _mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ); }
    friend vbool<8> operator<=(vfloat a, vfloat b) { return _mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ); }
    friend vbool<8> operator>(vfloat a, vfloat b) { return _mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ); }
    friend vbool<8> operator>=(vfloat a, vfloat b) { return _mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ); }
    friend vbool<8> operator==(vfloat a, vfloat b) { return _mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ); }
    // vminps(a, b) is a < b ? a : b (and maxps a > b ? a : b): the second
    // operand on NaN, as the scalar reference defines min and max.
    friend vfloat min(vfloat a, vfloat b) { return _mm256_min_ps(a.v, b.v); }
    friend vfloat max(vfloat a, vfloat b) { return _mm256_max_ps(a.v, b.v); }
    friend vfloat abs(vfloat a) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v); }
    friend vfloat sqrt(vfloat a) { return _mm256_sqrt_ps(a.v); }
    // Fused: a * b + c rounded once.
    friend vfloat madd(vfloat a, vfloat b, vfloat c) { return _mm256_fmadd_ps(a.v, b.v, c.v); }
    // Relative error <= 1.5 * 2^-12 (Intel SDM, VRCPPS / VRSQRTPS).
    friend vfloat rcp_estimate(vfloat a) { return _mm256_rcp_ps(a.v); }
    friend vfloat rsqrt_estimate(vfloat a) { return _mm256_rsqrt_ps(a.v); }
    friend vfloat select(vbool<8> m, vfloat a, vfloat b) { return _mm256_blendv_ps(b.v, a.v, m.v); }
    friend void store_masked(float* p, vbool<8> m, vfloat a) { _mm256_maskstore_ps(p, _mm256_castps_si256(m.v), a.v); }
};

template <>
struct vint<8> {
    static constexpr int width = 8;
    __m256i v;
    vint() = default;
    vint(__m256i x) : v(x) {}
    vint(std::int32_t i) : v(_mm256_set1_epi32(i)) {}
    static vint load(const std::int32_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
    void store(std::int32_t* p) const { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
    void stream(std::int32_t* p) const { _mm256_stream_si256(reinterpret_cast<__m256i*>(p), v); }

    friend vint operator+(vint a, vint b) { return _mm256_add_epi32(a.v, b.v); }
    friend vint operator-(vint a, vint b) { return _mm256_sub_epi32(a.v, b.v); }
    friend vint operator*(vint a, vint b) { return _mm256_mullo_epi32(a.v, b.v); }
    friend vint operator|(vint a, vint b) { return _mm256_or_si256(a.v, b.v); }
    friend vint operator&(vint a, vint b) { return _mm256_and_si256(a.v, b.v); }
    friend vint operator<<(vint a, int s) { return _mm256_sll_epi32(a.v, _mm_cvtsi32_si128(s)); }
    friend vint operator>>(vint a, int s) { return _mm256_sra_epi32(a.v, _mm_cvtsi32_si128(s)); }
    friend vbool<8> operator>=(vint a, vint b) {
        return _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_max_epi32(a.v, b.v), a.v));
    }
    friend vbool<8> operator<(vint a, vint b) { return _mm256_castsi256_ps(_mm256_cmpgt_epi32(b.v, a.v)); }
    friend vint mulhi16(vint a, vint b) { return _mm256_mulhi_epu16(a.v, b.v); }
    friend vfloat<8> to_float(vint a) { return _mm256_cvtepi32_ps(a.v); }
    friend void store_masked(std::uint32_t* p, vbool<8> m, vint a) {
        _mm256_maskstore_epi32(reinterpret_cast<int*>(p), _mm256_castps_si256(m.v), a.v);
    }
    friend vint select(vbool<8> m, vint a, vint b) { return _mm256_blendv_epi8(b.v, a.v, _mm256_castps_si256(m.v)); }
};

inline void stream_fence() { _mm_sfence(); }

// Round to nearest, ties to even (vcvtps2dq under the default MXCSR).
inline vint<8> round_to_int(vfloat<8> a) { return _mm256_cvtps_epi32(a.v); }
inline vint<8> truncate_to_int(vfloat<8> a) { return _mm256_cvttps_epi32(a.v); }
inline vint<8> as_int(vfloat<8> a) { return _mm256_castps_si256(a.v); }
inline vfloat<8> as_float(vint<8> a) { return _mm256_castsi256_ps(a.v); }
inline vint<8> gather(const std::int32_t* p, vint<8> i) { return _mm256_i32gather_epi32(p, i.v, 4); }
inline void gather_pair_order(const std::int32_t* p, vint<8> i, vint<8>& lo, vint<8>& hi) {
    const auto* q = reinterpret_cast<const long long*>(p);
    lo = _mm256_i32gather_epi64(q, _mm256_castsi256_si128(i.v), 8);
    hi = _mm256_i32gather_epi64(q, _mm256_extracti128_si256(i.v, 1), 8);
}
// Lanes 2 k and 2 k + 1 in 128-bit half k of the two vectors the unpacks
// interleave, so the even and odd lanes' pairs alternate as in pair order.
inline void gather_adjacent_pair_order(const std::int32_t* p, vint<8> i, vint<8>& lo, vint<8>& hi, vint<8>& next_lo,
                                       vint<8>& next_hi) {
    // Byte offsets, below 2^32: a zero-extended word each.
    alignas(32) std::uint32_t offset[8];
    (i << 3).store(reinterpret_cast<std::int32_t*>(offset));
    const char* bytes = reinterpret_cast<const char*>(p);
    const auto two = [&](int k) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(bytes + offset[k])); };
    const auto join = [&](int a, int b) { return _mm256_inserti128_si256(_mm256_castsi128_si256(two(a)), two(b), 1); };
    const __m256i even_lo = join(0, 2), odd_lo = join(1, 3), even_hi = join(4, 6), odd_hi = join(5, 7);
    lo = _mm256_unpacklo_epi64(even_lo, odd_lo);
    next_lo = _mm256_unpackhi_epi64(even_lo, odd_lo);
    hi = _mm256_unpacklo_epi64(even_hi, odd_hi);
    next_hi = _mm256_unpackhi_epi64(even_hi, odd_hi);
}
inline void to_pair_order(vint<8> i, vint<8>& lo, vint<8>& hi) {
    lo = _mm256_permutevar8x32_epi32(i.v, _mm256_setr_epi32(0, 0, 1, 1, 2, 2, 3, 3));
    hi = _mm256_permutevar8x32_epi32(i.v, _mm256_setr_epi32(4, 4, 5, 5, 6, 6, 7, 7));
}
inline void from_pair_order(vint<8> lo, vint<8> hi, vint<8>& first, vint<8>& second) {
    // Each half's even words before its odd ones, then the halves' evens and odds.
    const __m256i split = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
    const __m256i low = _mm256_permutevar8x32_epi32(lo.v, split), high = _mm256_permutevar8x32_epi32(hi.v, split);
    first = _mm256_permute2x128_si256(low, high, 0x20);
    second = _mm256_permute2x128_si256(low, high, 0x31);
}
inline void gather_pairs(const std::int32_t* p, vint<8> i, vint<8>& first, vint<8>& second) {
    vint<8> lo, hi;
    gather_pair_order(p, i, lo, hi);
    from_pair_order(lo, hi, first, second);
}

// compress: the set lanes' indices, 3 bits each, for every 8-bit mask.
inline constexpr auto compress_indices8 = [] {
    struct Table {
        std::uint32_t packed[256];
    } t{};
    for (unsigned m = 0; m < 256; ++m) {
        unsigned to = 0;
        for (unsigned l = 0; l < 8; ++l)
            if (m >> l & 1) t.packed[m] |= l << (3 * to++);
    }
    return t;
}();
inline __m256i compress_permutation(vbool<8> m) {
    const __m256i packed = _mm256_set1_epi32(std::int32_t(compress_indices8.packed[bits(m)]));
    return _mm256_and_si256(_mm256_srlv_epi32(packed, _mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21)),
                            _mm256_set1_epi32(7));
}
inline vfloat<8> compress(vfloat<8> a, vbool<8> m) { return _mm256_permutevar8x32_ps(a.v, compress_permutation(m)); }
inline vint<8> compress(vint<8> a, vbool<8> m) { return _mm256_permutevar8x32_epi32(a.v, compress_permutation(m)); }
inline void scatter(std::uint32_t* p, vint<8> i, vint<8> a, vbool<8> m) { scatter_lanes<8>(p, i, a, m); }
inline vfloat<8> permute(vfloat<8> t, vint<8> i) { return _mm256_permutevar8x32_ps(t.v, i.v); }
// As avx512.hpp's: the minima of a and ~a over the lanes of `m`, side by side.
inline void reduce_halves(vint<8> a, vbool<8> m, std::uint32_t& least, std::uint32_t& most) {
    const __m256i none = _mm256_set1_epi32(-1), in = _mm256_castps_si256(m.v);
    const __m256i low = _mm256_blendv_epi8(none, a.v, in);
    const __m256i high = _mm256_blendv_epi8(none, _mm256_xor_si256(a.v, none), in);
    __m256i v =
        _mm256_min_epu16(_mm256_permute2x128_si256(low, high, 0x20), _mm256_permute2x128_si256(low, high, 0x31));
    v = _mm256_min_epu16(v, _mm256_shuffle_epi32(v, 0x4e));
    v = _mm256_min_epu16(v, _mm256_shuffle_epi32(v, 0xb1));
    least = std::uint32_t(_mm_cvtsi128_si32(_mm256_castsi256_si128(v)));
    most = ~std::uint32_t(_mm_cvtsi128_si32(_mm256_extracti128_si256(v, 1)));
}

}  // namespace raster::simd

#include "fast_math.hpp"
