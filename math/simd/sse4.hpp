// Width-4 lanes on SSE4.1 (lanes.hpp's interface). Include only from a
// translation unit compiled with -msse4.1 (pipeline/isa/sse4.cpp, its tests).
// Section order, shared by every width: vbool, vfloat, vint, conversions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <immintrin.h>

#include "simd/lanes.hpp"

namespace raster::simd {

template <>
struct vbool<4> {
    __m128 v;  // all ones or all zeros per lane
    vbool() = default;
    vbool(__m128 m) : v(m) {}
    vbool(bool b) : v(_mm_castsi128_ps(_mm_set1_epi32(b ? -1 : 0))) {}
    friend vbool operator&(vbool a, vbool b) { return _mm_and_ps(a.v, b.v); }
    friend vbool operator|(vbool a, vbool b) { return _mm_or_ps(a.v, b.v); }
    friend vbool andnot(vbool a, vbool b) { return _mm_andnot_ps(a.v, b.v); }
    friend bool any(vbool a) { return _mm_movemask_ps(a.v) != 0; }
    friend bool all(vbool a) { return _mm_movemask_ps(a.v) == 0xf; }
    friend std::uint32_t bits(vbool a) { return std::uint32_t(_mm_movemask_ps(a.v)); }
};

template <>
struct vfloat<4> {
    static constexpr int width = 4;
    __m128 v;
    vfloat() = default;
    vfloat(__m128 x) : v(x) {}
    vfloat(float f) : v(_mm_set1_ps(f)) {}
    static vfloat load(const float* p) { return _mm_loadu_ps(p); }
    void store(float* p) const { _mm_storeu_ps(p, v); }
    void stream(float* p) const { _mm_stream_ps(p, v); }

    friend vfloat operator+(vfloat a, vfloat b) { return _mm_add_ps(a.v, b.v); }
    friend vfloat operator-(vfloat a, vfloat b) { return _mm_sub_ps(a.v, b.v); }
    friend vfloat operator*(vfloat a, vfloat b) { return _mm_mul_ps(a.v, b.v); }
    friend vfloat operator/(vfloat a, vfloat b) { return _mm_div_ps(a.v, b.v); }
    friend vfloat operator-(vfloat a) { return _mm_xor_ps(a.v, _mm_set1_ps(-0.0f)); }
    vfloat& operator+=(vfloat b) {
        v = _mm_add_ps(v, b.v);
        return *this;
    }
    vfloat& operator*=(vfloat b) {
        v = _mm_mul_ps(v, b.v);
        return *this;
    }
    // Ordered comparisons: false when either side is NaN, as in C++.
    friend vbool<4> operator<(vfloat a, vfloat b) { return _mm_cmplt_ps(a.v, b.v); }
    friend vbool<4> operator<=(vfloat a, vfloat b) { return _mm_cmple_ps(a.v, b.v); }
    friend vbool<4> operator>(vfloat a, vfloat b) { return _mm_cmpgt_ps(a.v, b.v); }
    friend vbool<4> operator>=(vfloat a, vfloat b) { return _mm_cmpge_ps(a.v, b.v); }
    friend vbool<4> operator==(vfloat a, vfloat b) { return _mm_cmpeq_ps(a.v, b.v); }
    // minps(a, b) is a < b ? a : b (and maxps a > b ? a : b): the second
    // operand on NaN, as the scalar reference defines min and max.
    friend vfloat min(vfloat a, vfloat b) { return _mm_min_ps(a.v, b.v); }
    friend vfloat max(vfloat a, vfloat b) { return _mm_max_ps(a.v, b.v); }
    friend vfloat abs(vfloat a) { return _mm_andnot_ps(_mm_set1_ps(-0.0f), a.v); }
    friend vfloat sqrt(vfloat a) { return _mm_sqrt_ps(a.v); }
    // No FMA in SSE4.1: a multiply and an add, each rounded.
    friend vfloat madd(vfloat a, vfloat b, vfloat c) { return _mm_add_ps(_mm_mul_ps(a.v, b.v), c.v); }
    // Relative error <= 1.5 * 2^-12 (Intel SDM, RCPPS / RSQRTPS).
    friend vfloat rcp_estimate(vfloat a) { return _mm_rcp_ps(a.v); }
    friend vfloat rsqrt_estimate(vfloat a) { return _mm_rsqrt_ps(a.v); }
    friend vfloat select(vbool<4> m, vfloat a, vfloat b) { return _mm_blendv_ps(b.v, a.v, m.v); }
    // A read-modify-write of all four lanes: the caller owns the memory.
    friend void store_masked(float* p, vbool<4> m, vfloat a) {
        _mm_storeu_ps(p, _mm_blendv_ps(_mm_loadu_ps(p), a.v, m.v));
    }
};

template <>
struct vint<4> {
    static constexpr int width = 4;
    __m128i v;
    vint() = default;
    vint(__m128i x) : v(x) {}
    vint(std::int32_t i) : v(_mm_set1_epi32(i)) {}
    static vint load(const std::int32_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
    void store(std::int32_t* p) const { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }
    void stream(std::int32_t* p) const { _mm_stream_si128(reinterpret_cast<__m128i*>(p), v); }

    friend vint operator+(vint a, vint b) { return _mm_add_epi32(a.v, b.v); }
    friend vint operator-(vint a, vint b) { return _mm_sub_epi32(a.v, b.v); }
    friend vint operator*(vint a, vint b) { return _mm_mullo_epi32(a.v, b.v); }
    friend vint operator|(vint a, vint b) { return _mm_or_si128(a.v, b.v); }
    friend vint operator&(vint a, vint b) { return _mm_and_si128(a.v, b.v); }
    friend vint operator<<(vint a, int s) { return _mm_sll_epi32(a.v, _mm_cvtsi32_si128(s)); }
    friend vint operator>>(vint a, int s) { return _mm_sra_epi32(a.v, _mm_cvtsi32_si128(s)); }
    friend vbool<4> operator>=(vint a, vint b) {
        return _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_max_epi32(a.v, b.v), a.v));
    }
    friend vbool<4> operator<(vint a, vint b) { return _mm_castsi128_ps(_mm_cmplt_epi32(a.v, b.v)); }
    friend vint mulhi16(vint a, vint b) { return _mm_mulhi_epu16(a.v, b.v); }
    friend vfloat<4> to_float(vint a) { return _mm_cvtepi32_ps(a.v); }
    friend void store_masked(std::uint32_t* p, vbool<4> m, vint a) {
        float* f = reinterpret_cast<float*>(p);
        _mm_storeu_ps(f, _mm_blendv_ps(_mm_loadu_ps(f), _mm_castsi128_ps(a.v), m.v));
    }
    friend vint select(vbool<4> m, vint a, vint b) { return _mm_blendv_epi8(b.v, a.v, _mm_castps_si128(m.v)); }
};

inline void stream_fence() { _mm_sfence(); }

// Round to nearest, ties to even (cvtps2dq under the default MXCSR).
inline vint<4> round_to_int(vfloat<4> a) { return _mm_cvtps_epi32(a.v); }
inline vint<4> truncate_to_int(vfloat<4> a) { return _mm_cvttps_epi32(a.v); }
inline vint<4> as_int(vfloat<4> a) { return _mm_castps_si128(a.v); }
inline vfloat<4> as_float(vint<4> a) { return _mm_castsi128_ps(a.v); }
// SSE4 has no gather: four loads.
inline vint<4> gather(const std::int32_t* p, vint<4> i) {
    return _mm_setr_epi32(p[_mm_cvtsi128_si32(i.v)], p[_mm_extract_epi32(i.v, 1)], p[_mm_extract_epi32(i.v, 2)],
                          p[_mm_extract_epi32(i.v, 3)]);
}
// Pair order: (a0 b0 a1 b1) and (a2 b2 a3 b3).
inline void gather_pair_order(const std::int32_t* p, vint<4> i, vint<4>& lo, vint<4>& hi) {
    const auto pair = [p](int k) {
        return _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p + 2 * std::ptrdiff_t(k)));
    };
    lo = _mm_unpacklo_epi64(pair(_mm_cvtsi128_si32(i.v)), pair(_mm_extract_epi32(i.v, 1)));
    hi = _mm_unpacklo_epi64(pair(_mm_extract_epi32(i.v, 2)), pair(_mm_extract_epi32(i.v, 3)));
}
inline void gather_adjacent_pair_order(const std::int32_t* p, vint<4> i, vint<4>& lo, vint<4>& hi, vint<4>& next_lo,
                                       vint<4>& next_hi) {
    // Byte offsets, below 2^32: a zero-extended word each.
    alignas(16) std::uint32_t offset[4];
    (i << 3).store(reinterpret_cast<std::int32_t*>(offset));
    const char* bytes = reinterpret_cast<const char*>(p);
    const auto two = [&](int k) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(bytes + offset[k])); };
    const __m128i l0 = two(0), l1 = two(1), l2 = two(2), l3 = two(3);
    lo = _mm_unpacklo_epi64(l0, l1);
    next_lo = _mm_unpackhi_epi64(l0, l1);
    hi = _mm_unpacklo_epi64(l2, l3);
    next_hi = _mm_unpackhi_epi64(l2, l3);
}
inline void to_pair_order(vint<4> i, vint<4>& lo, vint<4>& hi) {
    lo = _mm_shuffle_epi32(i.v, _MM_SHUFFLE(1, 1, 0, 0));
    hi = _mm_shuffle_epi32(i.v, _MM_SHUFFLE(3, 3, 2, 2));
}
inline void from_pair_order(vint<4> lo, vint<4> hi, vint<4>& first, vint<4>& second) {
    const __m128 l = _mm_castsi128_ps(lo.v), h = _mm_castsi128_ps(hi.v);
    first = _mm_castps_si128(_mm_shuffle_ps(l, h, _MM_SHUFFLE(2, 0, 2, 0)));
    second = _mm_castps_si128(_mm_shuffle_ps(l, h, _MM_SHUFFLE(3, 1, 3, 1)));
}
inline void gather_pairs(const std::int32_t* p, vint<4> i, vint<4>& first, vint<4>& second) {
    vint<4> lo, hi;
    gather_pair_order(p, i, lo, hi);
    from_pair_order(lo, hi, first, second);
}

// compress: the byte shuffle that moves the set lanes down, for every 4-bit mask.
inline constexpr auto compress_shuffles4 = [] {
    struct Table {
        alignas(16) std::uint8_t bytes[16][16];
    } t{};
    for (unsigned m = 0; m < 16; ++m) {
        unsigned to = 0;
        for (unsigned l = 0; l < 4; ++l)
            if (m >> l & 1) {
                for (unsigned b = 0; b < 4; ++b) t.bytes[m][4 * to + b] = std::uint8_t(4 * l + b);
                ++to;
            }
    }
    return t;
}();
inline vint<4> compress(vint<4> a, vbool<4> m) {
    return _mm_shuffle_epi8(a.v, _mm_load_si128(reinterpret_cast<const __m128i*>(compress_shuffles4.bytes[bits(m)])));
}
inline vfloat<4> compress(vfloat<4> a, vbool<4> m) { return as_float(compress(as_int(a), m)); }
inline void scatter(std::uint32_t* p, vint<4> i, vint<4> a, vbool<4> m) { scatter_lanes<4>(p, i, a, m); }

}  // namespace raster::simd

#include "fast_math.hpp"
