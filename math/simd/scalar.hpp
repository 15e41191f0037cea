// Width-1 lanes: the scalar reference implementation of lanes.hpp. Plain C++,
// exact library functions (std::sqrt, std::pow, division) where the wider
// widths use math/fast_math.hpp, so the scalar backend is the ground truth
// for the SIMD ones. Section order, shared by every width: vbool, vfloat,
// vint, conversions.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "simd/lanes.hpp"

namespace raster::simd {

template <>
struct vbool<1> {
    bool v;
    vbool() = default;
    constexpr vbool(bool b) : v(b) {}
    friend vbool operator&(vbool a, vbool b) { return a.v && b.v; }
    friend vbool operator|(vbool a, vbool b) { return a.v || b.v; }
    friend vbool andnot(vbool a, vbool b) { return !a.v && b.v; }  // ~a & b
    friend bool any(vbool a) { return a.v; }
    friend bool all(vbool a) { return a.v; }
    friend std::uint32_t bits(vbool a) { return a.v ? 1u : 0u; }
};

template <>
struct vfloat<1> {
    static constexpr int width = 1;
    float v;
    vfloat() = default;
    constexpr vfloat(float f) : v(f) {}
    static vfloat load(const float* p) { return *p; }
    void store(float* p) const { *p = v; }
    void stream(float* p) const { *p = v; }

    friend vfloat operator+(vfloat a, vfloat b) { return a.v + b.v; }
    friend vfloat operator-(vfloat a, vfloat b) { return a.v - b.v; }
    friend vfloat operator*(vfloat a, vfloat b) { return a.v * b.v; }
    friend vfloat operator/(vfloat a, vfloat b) { return a.v / b.v; }
    friend vfloat operator-(vfloat a) { return -a.v; }
    vfloat& operator+=(vfloat b) {
        v += b.v;
        return *this;
    }
    vfloat& operator*=(vfloat b) {
        v *= b.v;
        return *this;
    }
    friend vbool<1> operator<(vfloat a, vfloat b) { return a.v < b.v; }
    friend vbool<1> operator<=(vfloat a, vfloat b) { return a.v <= b.v; }
    friend vbool<1> operator>(vfloat a, vfloat b) { return a.v > b.v; }
    friend vbool<1> operator>=(vfloat a, vfloat b) { return a.v >= b.v; }
    friend vbool<1> operator==(vfloat a, vfloat b) { return a.v == b.v; }
    // minps/maxps semantics: the second operand when either is NaN, so
    // max(nan, 0) is 0 in every backend (a degenerate half-vector lights nothing).
    friend vfloat min(vfloat a, vfloat b) { return a.v < b.v ? a : b; }
    friend vfloat max(vfloat a, vfloat b) { return a.v > b.v ? a : b; }
    friend vfloat abs(vfloat a) { return std::fabs(a.v); }
    friend vfloat sqrt(vfloat a) { return std::sqrt(a.v); }
    friend vfloat madd(vfloat a, vfloat b, vfloat c) { return a.v * b.v + c.v; }
    // The estimates are exact here: the reference has no error to refine.
    friend vfloat rcp_estimate(vfloat a) { return 1.0f / a.v; }
    friend vfloat rsqrt_estimate(vfloat a) { return 1.0f / std::sqrt(a.v); }
    friend vfloat rcp(vfloat a) { return 1.0f / a.v; }
    friend vfloat rsqrt(vfloat a) { return 1.0f / std::sqrt(a.v); }
    friend vfloat pow(vfloat a, vfloat b) { return std::pow(a.v, b.v); }
    friend vfloat powi(vfloat a, unsigned e) { return std::pow(a.v, float(e)); }
    friend vfloat exp2(vfloat a) { return std::exp2(a.v); }
    friend vfloat log2(vfloat a) { return std::log2(a.v); }
    friend vfloat select(vbool<1> m, vfloat a, vfloat b) { return m.v ? a : b; }
    friend void store_masked(float* p, vbool<1> m, vfloat a) {
        if (m.v) *p = a.v;
    }
};

template <>
struct vint<1> {
    static constexpr int width = 1;
    std::int32_t v;
    vint() = default;
    constexpr vint(std::int32_t i) : v(i) {}
    static vint load(const std::int32_t* p) { return *p; }
    void store(std::int32_t* p) const { *p = v; }
    void stream(std::int32_t* p) const { *p = v; }

    // Wrapping arithmetic, as the SIMD instructions do (no signed-overflow UB).
    friend vint operator+(vint a, vint b) { return std::int32_t(std::uint32_t(a.v) + std::uint32_t(b.v)); }
    friend vint operator-(vint a, vint b) { return std::int32_t(std::uint32_t(a.v) - std::uint32_t(b.v)); }
    friend vint operator*(vint a, vint b) { return std::int32_t(std::uint32_t(a.v) * std::uint32_t(b.v)); }
    friend vint operator|(vint a, vint b) { return a.v | b.v; }
    friend vint operator&(vint a, vint b) { return a.v & b.v; }
    friend vint operator<<(vint a, int s) { return std::int32_t(std::uint32_t(a.v) << s); }
    friend vint operator>>(vint a, int s) { return a.v >> s; }  // arithmetic (C++20)
    friend vbool<1> operator>=(vint a, vint b) { return a.v >= b.v; }
    friend vbool<1> operator<(vint a, vint b) { return a.v < b.v; }
    friend vint mulhi16(vint a, vint b) {
        const auto x = std::uint32_t(a.v), y = std::uint32_t(b.v);
        const std::uint32_t low = ((x & 0xffffu) * (y & 0xffffu)) >> 16, high = ((x >> 16) * (y >> 16)) >> 16;
        return std::int32_t(low | high << 16);
    }
    friend vfloat<1> to_float(vint a) { return static_cast<float>(a.v); }
    friend void store_masked(std::uint32_t* p, vbool<1> m, vint a) {
        if (m.v) *p = std::uint32_t(a.v);
    }
    friend vint select(vbool<1> m, vint a, vint b) { return m.v ? a : b; }
};

inline void stream_fence() {}  // stream() is a plain store here

// Round to nearest, ties to even, as cvtps2dq does under the default MXCSR.
inline vint<1> round_to_int(vfloat<1> a) { return static_cast<std::int32_t>(std::nearbyint(a.v)); }
inline vint<1> truncate_to_int(vfloat<1> a) { return static_cast<std::int32_t>(a.v); }
inline vint<1> as_int(vfloat<1> a) { return std::bit_cast<std::int32_t>(a.v); }
inline vfloat<1> as_float(vint<1> a) { return std::bit_cast<float>(a.v); }
inline vint<1> gather(const std::int32_t* p, vint<1> i) { return p[i.v]; }
// One lane: its pair is the two vints, so pair order is lane order.
inline void gather_pair_order(const std::int32_t* p, vint<1> i, vint<1>& lo, vint<1>& hi) {
    lo = p[2 * std::ptrdiff_t(i.v)];
    hi = p[2 * std::ptrdiff_t(i.v) + 1];
}
inline void gather_adjacent_pair_order(const std::int32_t* p, vint<1> i, vint<1>& lo, vint<1>& hi, vint<1>& next_lo,
                                       vint<1>& next_hi) {
    gather_pair_order(p, i, lo, hi);
    gather_pair_order(p, i + vint<1>(1), next_lo, next_hi);
}
inline void to_pair_order(vint<1> i, vint<1>& lo, vint<1>& hi) { lo = hi = i; }
inline void from_pair_order(vint<1> lo, vint<1> hi, vint<1>& first, vint<1>& second) {
    first = lo;
    second = hi;
}
inline void gather_pairs(const std::int32_t* p, vint<1> i, vint<1>& first, vint<1>& second) {
    gather_pair_order(p, i, first, second);
}
inline vfloat<1> compress(vfloat<1> a, vbool<1>) { return a; }
inline vint<1> compress(vint<1> a, vbool<1>) { return a; }
inline void scatter(std::uint32_t* p, vint<1> i, vint<1> a, vbool<1> m) {
    if (m.v) p[i.v] = std::uint32_t(a.v);
}

}  // namespace raster::simd
