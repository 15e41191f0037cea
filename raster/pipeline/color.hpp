// The 8-bit color encoding, written once: the fragment stage (shade.inl, at
// every lane width), flat shading's one color per triangle and the
// background fill (pack_color) all go through srgb_encode8, so a background
// and a surface of the same linear color get the same bytes on every ISA.
#pragma once

#include <bit>
#include <cstdint>

#include <glm/vec3.hpp>

#include "simd/lanes.hpp"

namespace raster::pipeline {

// The reference: IEC 61966-2-1's sRGB transfer curve of c in [0, 1] in float
// (std::pow), scaled by 255 and rounded to nearest. The table below is built
// from it and tests/test_color.cpp holds every ISA's encoder to it.
std::int32_t srgb_encode8_reference(float c);

// The same by table, exact to the reference. A float c in [2^-13, 1] is
// split by its bits: the exponent and the top 7 mantissa bits pick an entry,
// the low 16 bits are the place in it. The curve's steps are at least 0.009
// apart, and no entry is wider than 0.004, so an entry holds at most one
// step: it stores the 8-bit value v at its first float and where the step
// to v + 1 falls, as v 2^16 + (2^16 - t) for a step t floats in (2^16 if
// none), so that (entry + low bits) >> 16 is v, plus 1 from t on. Below
// 2^-13 the curve rounds to 0, as it does at 2^-13.
struct SrgbTable {
    static constexpr std::int32_t first = 0x39000000;  // the bits of 2^-13
    static constexpr int low_bits = 16;
    static constexpr int entries = ((0x3f800000 - first) >> low_bits) + 1;  // up to 1.0f
    std::int32_t entry[entries];
    // 255 * 1.055 * 2^(5 e / 12) at e + 9 for the binades e = -9 to 0
    // (srgb_encode8 at width 16).
    alignas(64) float binade_scale[16];
};
// Built from the reference on first use (thread-safe; cheap: about 2,300
// evaluations of the reference, for the curve's 255 steps).
const SrgbTable& srgb_table();

// srgb_encode8_reference of each lane by the table, c in [0, 1] (saturated:
// no NaN).
template <int N>
[[gnu::always_inline]] inline simd::vint<N> srgb_encode8_by_table(simd::vfloat<N> c, const SrgbTable& table) {
    using I = simd::vint<N>;
    const I bits = as_int(max(c, simd::vfloat<N>(0x1p-13f)));
    const I low = bits & I((1 << SrgbTable::low_bits) - 1);
    return (gather(table.entry, (bits - I(SrgbTable::first)) >> SrgbTable::low_bits) + low) >> SrgbTable::low_bits;
}

// The same, the lanes that matter being `live`. At width 16, where three
// gathers cost more than the arithmetic (docs/llvmpipe.md, "The kernel's
// measured choices"), by arithmetic: c =
// 2^e m with m in [1, 2) gives c^(5/12) = 2^(5e/12) m^(5/12), the first
// factor from a register (permute), the second a degree-5 polynomial in
// m - 1.5 (relative error 1.8e-6, so 255 times the curve is within 6e-4 with
// float rounding); rounded to nearest, that is the reference's value unless
// it lies within 2e-3 of a rounding boundary, and only lanes that do (about
// 0.4% of them) take the table.
template <int N>
[[gnu::always_inline]] inline simd::vint<N> srgb_encode8(simd::vfloat<N> c, const SrgbTable& table,
                                                         simd::vbool<N> live) {
    if constexpr (N == 16) {
        using F = simd::vfloat<N>;
        using I = simd::vint<N>;
        const I bits = as_int(c);
        const F u = as_float((bits & I(0x7fffff)) | I(0x3f800000)) - F(1.5f);
        F p = madd(F(0.005143488f), u, F(-0.010651430f));
        p = madd(p, u, F(0.022452693f));
        p = madd(p, u, F(-0.063861054f));
        p = madd(p, u, F(0.32890446f));
        p = madd(p, u, F(1.1840523f));
        // Lanes below 2^-9 index the register at random; they are all in
        // the linear part (c <= 0.0031308).
        const F scale = permute(F::load(table.binade_scale), (bits >> 23) - I(118));
        const F curve = madd(scale, p, F(-255.0f * 0.055f));
        const F y = select(c <= F(0.0031308f), c * F(12.92f * 255.0f), curve);
        const I rounded = round_to_int(y);
        const simd::vbool<N> near = abs(y - to_float(rounded)) > F(0.5f - 2e-3f);
        if (!any(near & live)) return rounded;
        return select(near, srgb_encode8_by_table<N>(c, table), rounded);
    } else {
        return srgb_encode8_by_table<N>(c, table);
    }
}

// The sRGB transfer curve's inverse at each 8-bit value, in float: what a
// blend reads back from an sRGB-encoded target (shade.inl) and what an
// sRGB texture's texels decode to (raster/scene/texture.cpp).
// Kept as the floats' bits, so that the lanes gather them.
struct SrgbDecodeTable {
    alignas(64) std::int32_t bits[256];
    float operator[](int i) const { return std::bit_cast<float>(bits[i]); }
};
const SrgbDecodeTable& srgb_decode8_table();

// A linear color packed as RGBA8, alpha 255: each channel clamped to [0, 1]
// (NaN to 0), sRGB-encoded if `srgb`, rounded to nearest, as the fragment
// stage does (renderer.hpp, Conventions).
std::uint32_t pack_color(const glm::vec3& color, bool srgb);

}  // namespace raster::pipeline
