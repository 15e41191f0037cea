// The local lighting equation of docs/scene-format.md, written once over lane
// types so the vertex stage (Gouraud), setup (flat) and the fragment stage
// (Phong) of every ISA evaluate the same formula:
//
//   I = emission + sum_ambient(R_a * color)
//       + sum_i f*s * (R_a*A_i + R_d*D_i*max(0, n.l) + R_s*S_i*spec)
//
// f = 1 / (a + b d + c d^2) for point and spot lights (1 for directional),
// s = max(0, -l.s_dir)^exponent inside the spot cone and 0 outside (1 for
// non-spots); spec = max(0, r.v)^shininess (Phong) or max(0, n.h)^shininess
// (Blinn-Phong), and 0 where n.l <= 0. Two-sided lighting flips n toward each
// light before both terms.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "simd/lanes.hpp"
#include "pipeline/shadow_lookup.hpp"
#include "raster/limits.hpp"
#include "raster/types.hpp"

namespace raster::pipeline {

struct ClipVertex;  // vertex.hpp

// x^exponent for the specular and spot terms, x >= 0. Wider than 1 lane it
// is 0 where x <= floor, i.e. where x^exponent <= 2^-24: times the light's
// colors, far below one 8-bit step (1/255 of a channel's [0, 1]), and below
// the range where fast pow is accurate at all (math/fast_math.hpp). That
// lets powi start from x >= floor, so no partial power is subnormal, and a
// lane-set whose live lanes all have x <= floor skips the power. The scalar
// reference is std::pow everywhere.
struct PowerTerm {
    float exponent = 0.0f;
    float floor = -1.0f;  // 2^(-24 / exponent); -1 for exponent 0 (x^0 = 1)
    int integer = 0;      // the exponent if it is an integer in [0, 256] (powi), else -1
};

PowerTerm make_power_term(float exponent);

// One non-ambient light with the material's colors folded in (built once per
// draw, so the per-pixel loop multiplies nothing it does not have to).
struct ShadeLight {
    LightType type = LightType::directional;
    glm::vec3 position{0.0f};
    glm::vec3 to_light{0.0f};  // directional: unit vector toward the light
    glm::vec3 spot_direction{0.0f};
    glm::vec3 ka{0.0f}, kd{0.0f}, ks{0.0f};  // R_a*A_i, R_d*D_i, R_s*S_i
    glm::vec3 attenuation{1.0f, 0.0f, 0.0f};
    float cos_cutoff = -1.0f;
    PowerTerm spot;            // the spot exponent
    bool has_ambient = false;  // ka != 0
    bool has_specular = false;
    const ShadowLookup* shadow = nullptr;  // its shadow map, if it has one (shadow_visibility)
};

// Everything the lighting equation needs for one draw.
struct ShadeParams {
    glm::vec3 base{0.0f};  // emission + R_a * (sum of ambient light colors)
    // The two terms of `base` apart, for a surface draw's split (LitParts).
    glm::vec3 emission{0.0f}, ambient{0.0f};
    glm::vec3 eye{0.0f};
    PowerTerm specular;  // the shininess
    Reflection reflection = Reflection::phong;
    bool two_sided = false;
    // Its lights: [first_light, first_light + light_count) of the frame's
    // ShadeLight array. An index range, not a span, since that array grows
    // (and may move) as later draws are added.
    std::uint32_t first_light = 0, light_count = 0;

    // This draw's lights within `all`, the array make_shade_params appended to.
    std::span<const ShadeLight> lights_in(std::span<const ShadeLight> all) const {
        return std::span<const ShadeLight>(all.data() + first_light, light_count);
    }
};

// Folds `material` into `lights`; the ShadeLight records are appended to
// `storage` (reused across draws), and the result's light range says where.
// `shadows`, if not empty, holds each light's shadow map or nullptr.
ShadeParams make_shade_params(const Material& material, std::span<const Light> lights, const glm::vec3& eye,
                              const RenderOptions& options, std::vector<ShadeLight>& storage,
                              std::span<const ShadowLookup* const> shadows = {});

template <class F>
struct V3 {
    F x, y, z;
};

template <class F>
inline V3<F> operator+(const V3<F>& a, const V3<F>& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class F>
inline V3<F> operator-(const V3<F>& a, const V3<F>& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class F>
inline V3<F> operator*(const V3<F>& a, F s) {
    return {a.x * s, a.y * s, a.z * s};
}
// The sums of products go through madd: fused on FMA ISAs (one rounding, one
// instruction, where shading may differ from scalar in the last bit; never
// depth, lanes.hpp), and at width 1 the same a * b + c, in the same order,
// as written out.
template <class F>
inline F dot(const V3<F>& a, const V3<F>& b) {
    return madd(a.z, b.z, madd(a.y, b.y, a.x * b.x));
}
template <class F>
inline V3<F> madd(const V3<F>& a, F s, const V3<F>& c) {
    return {madd(a.x, s, c.x), madd(a.y, s, c.y), madd(a.z, s, c.z)};
}
template <class F>
inline V3<F> splat(const glm::vec3& v) {
    return {F(v.x), F(v.y), F(v.z)};
}
template <class F>
inline V3<F> normalize(const V3<F>& a) {
    return a * rsqrt(dot(a, a));
}
// Clamp to [0, 1] with NaN (a light exactly at the surface, l + v = 0) to 0:
// min and max return their second operand on NaN (lanes.hpp), so min(1, NaN)
// passes the NaN on and max(NaN, 0) makes it 0.
template <class F>
inline F saturate(F x) {
    return max(min(F(1.0f), x), F(0.0f));
}

template <int N>
[[gnu::always_inline]] inline simd::vfloat<N> power(simd::vfloat<N> x, const PowerTerm& p) {
    using F = simd::vfloat<N>;
    if constexpr (N == 1) {
        return pow(x, F(p.exponent));
    } else {
        const F y = p.integer >= 0 ? powi(max(x, F(p.floor)), unsigned(p.integer)) : pow(x, F(p.exponent));
        return select(x > F(p.floor), y, F(0.0f));
    }
}

// The most summary squares shadow_lit reads for a lane group; a group
// whose windows reach more (a map much finer than the screen) goes
// straight to its texels, where they rarely agree anyway.
inline constexpr int shadow_summary_squares = 9;

// How many texels of the (2 Reach + 1)^2 window centred on texel (i, j)
// of `m` hold at least `reference`, in the lanes of `wanted`
// (shadow_visibility).
//
// The map's border (shadow_lookup.hpp) stands for the clamping, so every
// texel of the window is at a fixed offset from (i, j). At 16 lanes, when
// the windows of the wanted lanes fit shadow_span columns of at most 16
// rows, as they do where a lane group covers about as many texels as
// pixels, each of those rows is two loads, and each lane picks its texels
// out of them (permute) instead of gathering them from memory: the same
// texels and comparisons, so the same count, for a fraction of the cost of
// 9 or 25 gathers.
//
// First the map's summary (ShadowLookup::summary): over the squares the
// wanted lanes' windows reach, if the least texel is at least a lane's
// reference, every texel of its window is (the same float >=), and if the
// greatest is not, none is; a NaN reference fails both compares, as it
// fails every texel's. When that settles every wanted lane, no texel is
// read.
template <int N, int Reach>
[[gnu::always_inline]] inline simd::vfloat<N> shadow_lit(const ShadowLookup& m, simd::vint<N> i, simd::vint<N> j,
                                                         simd::vfloat<N> reference, simd::vbool<N> wanted) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    constexpr int width = 2 * Reach + 1;
    // The least and greatest i and j of the wanted lanes.
    std::int32_t i0, i1, j0, j1;
    if constexpr (N >= 8) {
        // A wanted lane's i and j are in [0, N), N <= max_shadow_resolution
        // < 2^16: both fit one lane's halves, reduced together.
        static_assert(max_shadow_resolution <= 0x10000);
        std::uint32_t least, most;
        reduce_halves((j << 16) | i, wanted, least, most);
        i0 = std::int32_t(least & 0xffff), j0 = std::int32_t(least >> 16);
        i1 = std::int32_t(most & 0xffff), j1 = std::int32_t(most >> 16);
    } else {
        alignas(64) std::int32_t at_i[N], at_j[N];
        i.store(at_i);
        j.store(at_j);
        i0 = j0 = std::numeric_limits<std::int32_t>::max();
        i1 = j1 = std::numeric_limits<std::int32_t>::min();
        for (std::uint32_t set = bits(wanted); set != 0; set &= set - 1) {
            const int lane = __builtin_ctz(set);
            i0 = std::min(i0, at_i[lane]), i1 = std::max(i1, at_i[lane]);
            j0 = std::min(j0, at_j[lane]), j1 = std::max(j1, at_j[lane]);
        }
    }
    {
        const int last = m.resolution - 1, columns = shadow_summary_columns(m.resolution);
        // The clamped texels are in [0, N): unsigned, the division is a shift.
        const auto square_of = [](int texel) { return int(unsigned(texel) / unsigned(shadow_summary_tile)); };
        const int a0 = square_of(std::max(i0 - Reach, 0)), a1 = square_of(std::min(i1 + Reach, last));
        const int b0 = square_of(std::max(j0 - Reach, 0)), b1 = square_of(std::min(j1 + Reach, last));
        const float* const square = m.summary + 2 * (b0 * columns + a0);
        const auto settle = [&](float lo, float hi, F& count) {
            const auto all_lit = F(lo) >= reference, some_lit = F(hi) >= reference;
            count = select(all_lit, F(float(width * width)), F(0.0f));
            return !any(andnot(all_lit, some_lit & wanted));
        };
        F count;
        if (a1 - a0 <= 1 && b1 - b0 <= 1) {
            // At most 2 x 2 squares, the usual case, read as 2 x 2 (a0 or
            // b0 twice where there is one): no loop, whose exits a varying
            // count of squares would mispredict.
            const int da = 2 * (a1 - a0), db = 2 * (b1 - b0) * columns;
            const float lo = std::min(std::min(square[0], square[da]), std::min(square[db], square[db + da]));
            const float hi =
                std::max(std::max(square[1], square[da + 1]), std::max(square[db + 1], square[db + da + 1]));
            if (settle(lo, hi, count)) return count;
        } else if ((a1 - a0 + 1) * (b1 - b0 + 1) <= shadow_summary_squares) {
            float lo = square[0], hi = square[1];
            for (int b = b0; b <= b1; ++b)
                for (int a = a0; a <= a1; ++a) {
                    lo = std::min(lo, m.summary[2 * (b * columns + a)]);
                    hi = std::max(hi, m.summary[2 * (b * columns + a) + 1]);
                }
            if (settle(lo, hi, count)) return count;
        }
    }
    // One count per window column, so that the adds form 2 Reach + 1
    // short chains rather than one long one; their sum is exact.
    F lit[width];
    for (F& l : lit) l = F(0.0f);
    const auto total = [&] {
        F sum = lit[0];
        for (int di = 1; di < width; ++di) sum = sum + lit[di];
        return sum;
    };
    if constexpr (N == 16) {
        if (i1 - i0 + 2 * Reach < shadow_span && j1 - j0 + 2 * Reach < 16) {
            const I column = i - I(i0);  // of (i, j) in each row loaded, less Reach
            for (std::int32_t row = j0 - Reach; row <= j1 + Reach; ++row) {
                const float* from = m.texels + shadow_texel(i0 - Reach, row, m.stride);
                const F lo = F::load(from), hi = F::load(from + 16);
                const auto in_window = (j >= I(row - Reach)) & (j < I(row + Reach + 1));
                for (int di = 0; di < width; ++di)
                    lit[di] =
                        select(in_window & (permute(lo, hi, column + I(di)) >= reference), lit[di] + F(1.0f), lit[di]);
            }
            return total();
        }
    }
    const I center = j * I(m.stride) + i;
    // AVX2 and AVX-512 read the texels with the hardware gather (which may
    // read any type) through the lanes' integer gather; narrower widths,
    // whose gather is plain C++ loads, where an int read of a float would
    // break aliasing, read them as floats one lane at a time.
    const auto fetch = [&](const float* from) {
        if constexpr (N >= 8) {
            return as_float(gather(reinterpret_cast<const std::int32_t*>(from), center));
        } else {
            alignas(16) std::int32_t at[N];
            alignas(16) float value[N];
            center.store(at);
            for (int lane = 0; lane < N; ++lane) value[lane] = from[at[lane]];
            return F::load(value);
        }
    };
    for (int dj = -Reach; dj <= Reach; ++dj)
        for (int di = -Reach; di <= Reach; ++di)
            lit[di + Reach] = select(fetch(m.texels + shadow_texel(di, dj, m.stride)) >= reference,
                                     lit[di + Reach] + F(1.0f), lit[di + Reach]);
    return total();
}

// A shadowed light's visibility V at world points `p` (docs/scene-format.md,
// "Shadows"): the fraction of the pcf x pcf texels centred on p's texel
// (indices clamped to the map) whose depth is at least z_p - bias; 1 outside
// the map or [near, far]. Light-space coordinates take separate multiplies
// and adds (no madd), so ISAs differ here only where `p` does. Only the
// lanes in `live` need be right.
template <int N>
simd::vfloat<N> shadow_visibility(const ShadowLookup& m, const V3<simd::vfloat<N>>& p,
                                  simd::vbool<N> live = simd::vbool<N>(true)) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    const V3<F> d = p - splat<F>(m.origin);
    const auto along = [&](const glm::vec3& axis) { return (d.x * F(axis.x) + d.y * F(axis.y)) + d.z * F(axis.z); };
    const F x = along(m.x), y = along(m.y), z = -along(m.z);
    const F k = m.perspective ? F(m.scale) / z : F(m.scale);
    const F half(0.5f * float(m.resolution)), size(float(m.resolution));
    const F s = (F(1.0f) + x * k) * half, t = (F(1.0f) - y * k) * half;
    const auto inside = (z >= F(m.near)) & (z <= F(m.far)) & (s >= F(0.0f)) & (s < size) & (t >= F(0.0f)) & (t < size);
    const auto wanted = inside & live;
    if (!any(wanted)) return F(1.0f);
    const F reference = (z - F(m.near)) / F(m.far - m.near) - F(m.bias);
    // floor() of the coordinates of the wanted lanes, which are at least 0,
    // so truncation (others read texel 0).
    const auto texel = [&](F c) { return truncate_to_int(select(wanted, c, F(0.0f))); };
    const I i = texel(s), j = texel(t);
    const F lit = m.pcf == 1   ? shadow_lit<N, 0>(m, i, j, reference, wanted)
                  : m.pcf == 3 ? shadow_lit<N, 1>(m, i, j, reference, wanted)
                               : shadow_lit<N, 2>(m, i, j, reference, wanted);
    return select(inside, lit * F(1.0f / float(m.pcf * m.pcf)), F(1.0f));
}

// Lights one lane-set of surface points with `lights`, sp's own
// (sp.lights_in(the frame's)). `n` and `v` are unit vectors (v from the
// surface to the eye); `p` is the world position. Returns unclamped RGB;
// only the lanes in `live` (the covered pixels) need be right.
//
// A light's work stops as soon as it can add nothing to a live lane, which is
// exact: a lane strictly outside a spot's cone has s = 0, and one with n.l <= 0
// has diffuse and specular 0 (so with no ambient term of its own the light
// adds 0). Both tests count a NaN lane (a light exactly at the surface) as
// lit, so its NaN reaches the color as in the per-lane formula. The only
// lane-sets that differ are those where f is infinite (0 * inf); there the
// per-lane formula gives NaN, i.e. black, which no renderer means.
// Wider than 1 lane the specular power is skipped, also exactly, where every
// live lane has spec_base <= its floor (PowerTerm).
//
// With Split, for a surface draw (docs/textures.md), the result leaves out
// the emission and the specular terms go to `*specular` (set to their sum)
// instead: the maps then scale each part.
template <int N, bool Split = false>
V3<simd::vfloat<N>> evaluate_lighting(const ShadeParams& sp, std::span<const ShadeLight> lights,
                                      const V3<simd::vfloat<N>>& p, const V3<simd::vfloat<N>>& n,
                                      const V3<simd::vfloat<N>>& v, simd::vbool<N> live = simd::vbool<N>(true),
                                      V3<simd::vfloat<N>>* specular = nullptr) {
    using F = simd::vfloat<N>;
    const F zero(0.0f), one(1.0f);
    V3<F> color = splat<F>(Split ? sp.ambient : sp.base);
    if constexpr (Split) *specular = splat<F>(glm::vec3(0.0f));
    for (const ShadeLight& light : lights) {
        V3<F> l;
        F d = zero, d2 = zero;
        if (light.type == LightType::directional) {
            l = splat<F>(light.to_light);
        } else {
            const V3<F> to_light = splat<F>(light.position) - p;
            d2 = dot(to_light, to_light);
            const F inv_d = rsqrt(d2);
            d = d2 * inv_d;
            l = to_light * inv_d;
        }
        // Inside the cone (angle between -l and the axis <= cutoff) the spot
        // factor is max(0, -l.s)^exponent; outside it is 0.
        F cos_angle = zero;
        if (light.type == LightType::spot) {
            cos_angle = -dot(l, splat<F>(light.spot_direction));
            if (!any(andnot(cos_angle < F(light.cos_cutoff), live))) continue;
        }
        F n_dot_l = dot(n, l);
        V3<F> nn = n;
        if (sp.two_sided) {
            // Flip n toward the light: the diffuse term becomes |n.l|.
            const auto back = n_dot_l < zero;
            nn = {select(back, -n.x, n.x), select(back, -n.y, n.y), select(back, -n.z, n.z)};
            n_dot_l = abs(n_dot_l);
        }
        const auto lit = andnot(n_dot_l <= zero, live);
        if (!light.has_ambient && !any(lit)) continue;
        F scale = one;  // f * s
        if (light.type != LightType::directional) {
            const glm::vec3& k = light.attenuation;
            scale = rcp(madd(d2, F(k.z), madd(d, F(k.y), F(k.x))));
        }
        if (light.type == LightType::spot) {
            const F falloff = power<N>(max(cos_angle, zero), light.spot);
            scale = scale * select(cos_angle >= F(light.cos_cutoff), falloff, zero);
        }
        // A shadowed light's diffuse and specular terms are scaled by V,
        // which is in [0, 1] and so leaves them 0 where n.l <= 0, and a
        // spot's term is scaled by 0 outside its cone: V is looked up only
        // for the lit lanes inside it (the others' V is a finite don't-care).
        const auto shadowed = light.type == LightType::spot ? andnot(cos_angle < F(light.cos_cutoff), lit) : lit;
        const F visible = light.shadow && any(shadowed) ? shadow_visibility<N>(*light.shadow, p, shadowed) : one;
        const F diffuse = max(n_dot_l, zero) * visible;
        V3<F> term = madd(splat<F>(light.kd), diffuse, splat<F>(light.ka));
        if (light.has_specular && any(lit)) {
            F spec_base;
            if (sp.reflection == Reflection::phong) {
                // r = 2 (n.l) n - l, the mirror of l about n.
                const V3<F> r = nn * (F(2.0f) * n_dot_l) - l;
                spec_base = max(dot(r, v), zero);
            } else {
                const V3<F> h = normalize(l + v);
                spec_base = max(dot(nn, h), zero);
            }
            if (N == 1 || any(lit & (spec_base > F(sp.specular.floor)))) {
                const F spec = select(n_dot_l > zero, power<N>(spec_base, sp.specular), zero) * visible;
                if constexpr (Split) *specular = madd(splat<F>(light.ks), spec * scale, *specular);
                else term = madd(splat<F>(light.ks), spec, term);
            }
        }
        color = madd(term, scale, color);
    }
    return color;
}

// Lights one point and clamps the result to [0, 1] per channel: the vertex
// color of Gouraud shading and the face color of flat shading. `lights` as
// for evaluate_lighting.
glm::vec3 light_point(const ShadeParams& shade, std::span<const ShadeLight> lights, const glm::vec3& position,
                      const glm::vec3& normal);

// The same in a surface draw's two parts, each clamped: the ambient +
// diffuse sum (without emission) and the specular sum.
struct LitParts {
    glm::vec3 diffuse, specular;
};
LitParts light_point_parts(const ShadeParams& shade, std::span<const ShadeLight> lights, const glm::vec3& position,
                           const glm::vec3& normal);

// Sets each vertex's color from its world position and normal: light_point;
// or, given `specular` (one per vertex, a surface draw's), in the two parts
// of light_point_parts: the diffuse part to the color, the specular part to
// specular[i]. The scalar reference; each SIMD backend has a lane version of
// it (Backend::light_vertices, light_vertices.inl).
void light_vertices(const ShadeParams& shade, std::span<const ShadeLight> lights, std::span<ClipVertex> vertices,
                    std::span<glm::vec3> specular);
using LightVertices = void (*)(const ShadeParams& shade, std::span<const ShadeLight> lights,
                               std::span<ClipVertex> vertices, std::span<glm::vec3> specular);

}  // namespace raster::pipeline
