// Stage 5, fragment shading, for N lanes of pixels of one triangle: flat
// (the face color from setup), Gouraud (vertex colors interpolated
// perspective-correctly) or Phong (world position and normal interpolated
// perspective-correctly, the normal renormalized, lit per pixel). Returns
// packed RGBA8 for the lanes in `live` (the others are don't-cares, which lets
// the lighting skip work no live lane needs). Included by rasterize.inl inside
// an ISA's namespace.

// The perspective planes at N pixels (rasterize.inl evaluates them): 1/w and
// the barycentrics of v1 and v2 over w, each affine in screen space.
template <int N>
struct PerspectivePlanes {
    simd::vfloat<N> inv_w, bary1_w, bary2_w;
};

// Perspective-correct barycentrics of v1 and v2: b_i = (b_i/w)(x, y) / (1/w)(x, y).
template <int N>
struct Barycentrics {
    simd::vfloat<N> b1, b2;
};

template <int N>
Barycentrics<N> perspective_barycentrics(const PerspectivePlanes<N>& p) {
    const simd::vfloat<N> w = rcp(p.inv_w);
    return {p.bary1_w * w, p.bary2_w * w};
}

// a0 + b1 (a1 - a0) + b2 (a2 - a0) from the attribute slots at `slot`
// (madd: colors, not depth, may take the fused rounding; lighting.hpp).
template <int N>
V3<simd::vfloat<N>> interpolate(const float* slot, const Barycentrics<N>& b) {
    using F = simd::vfloat<N>;
    return {madd(b.b2, F(slot[6]), madd(b.b1, F(slot[3]), F(slot[0]))),
            madd(b.b2, F(slot[7]), madd(b.b1, F(slot[4]), F(slot[1]))),
            madd(b.b2, F(slot[8]), madd(b.b1, F(slot[5]), F(slot[2])))};
}

// Rounds channels in [0, 255] to 8 bits, alpha 255.
template <int N>
[[gnu::always_inline]] inline simd::vint<N> round_rgba8(simd::vfloat<N> r, simd::vfloat<N> g, simd::vfloat<N> b) {
    return round_to_int(r) | (round_to_int(g) << 8) | (round_to_int(b) << 16) |
           simd::vint<N>(std::int32_t(0xff000000u));
}

// Clamps to [0, 1], sRGB-encodes if Srgb (color.hpp: by `table`, to 8 bits)
// or else rounds to 8 bits, alpha 255.
template <int N, bool Srgb>
[[gnu::always_inline]] inline simd::vint<N> pack_rgba8(const V3<simd::vfloat<N>>& color, const SrgbTable* table,
                                                       simd::vbool<N> live) {
    using F = simd::vfloat<N>;
    const F r = saturate(color.x), g = saturate(color.y), b = saturate(color.z);
    if constexpr (Srgb) {
        return srgb_encode8<N>(r, *table, live) | (srgb_encode8<N>(g, *table, live) << 8) |
               (srgb_encode8<N>(b, *table, live) << 16) | simd::vint<N>(std::int32_t(0xff000000u));
    } else {
        const F scale(255.0f);
        return round_rgba8<N>(r * scale, g * scale, b * scale);
    }
}

// The same for linear colors already scaled by 255.
template <int N>
[[gnu::always_inline]] inline simd::vint<N> pack_scaled_rgba8(const V3<simd::vfloat<N>>& color) {
    using F = simd::vfloat<N>;
    const auto clamp = [](F c) { return min(max(c, F(0.0f)), F(255.0f)); };
    return round_rgba8<N>(clamp(color.x), clamp(color.y), clamp(color.z));
}

// A triangle's attribute slots as shade_fragments reads them, prepared once
// per triangle. Gouraud without sRGB interpolates its colors times 255
// (255 c0 + b1 255 (c1 - c0) + b2 255 (c2 - c0)), so rounding them to 8 bits
// needs no multiply per lane (gouraud_lowpoly at 1 thread: ~3% faster).
// Flat shading packs its one color here, by the encoder pack_rgba8 uses, and
// not again for every lane group.
template <Shading S, bool Srgb>
struct FragmentSlots {
    static constexpr bool scaled = S == Shading::gouraud && !Srgb;
    const float* slots;
    const SrgbTable* table = Srgb ? &srgb_table() : nullptr;
    std::uint32_t flat_rgba8 = 0;
    float scaled_colors[scaled ? 9 : 1];

    explicit FragmentSlots(const SetupTriangle& t) : slots(t.attributes) {
        if constexpr (scaled) {
            for (int i = 0; i < 9; ++i) scaled_colors[i] = t.attributes[i] * 255.0f;
            slots = scaled_colors;
        }
        if constexpr (S == Shading::flat) flat_rgba8 = pack_color({slots[0], slots[1], slots[2]}, Srgb);
    }
    FragmentSlots(const FragmentSlots&) = delete;  // `slots` may point into it
    FragmentSlots& operator=(const FragmentSlots&) = delete;
};

// Phong's lighting of the lanes: the interpolated world position and
// renormalized normal, lit (lighting.hpp), not clamped.
template <int N>
[[gnu::always_inline]] inline V3<simd::vfloat<N>> phong_color(const float* a, const Barycentrics<N>& b,
                                                              const DrawRecord& d, std::span<const ShadeLight> lights,
                                                              simd::vbool<N> live) {
    using F = simd::vfloat<N>;
    const V3<F> p = interpolate<N>(a, b);
    const V3<F> n = normalize(interpolate<N>(a + 9, b));
    const V3<F> v = normalize(splat<F>(d.shade.eye) - p);
    return evaluate_lighting<N>(d.shade, lights, p, n, v, live);
}

// The draw's shading mode is S and its sRGB flag Srgb (rasterize.inl
// dispatches per triangle); `lights` are the draw's own (Phong).
template <int N, Shading S, bool Srgb>
[[gnu::always_inline]] inline simd::vint<N> shade_fragments(const FragmentSlots<S, Srgb>& slots, const DrawRecord& d,
                                                            std::span<const ShadeLight> lights,
                                                            const PerspectivePlanes<N>& planes, simd::vbool<N> live) {
    if constexpr (S == Shading::flat) {
        return simd::vint<N>(std::int32_t(slots.flat_rgba8));
    } else {
        const float* a = slots.slots;
        const Barycentrics<N> b = perspective_barycentrics<N>(planes);
        if constexpr (S == Shading::gouraud) {
            if constexpr (FragmentSlots<S, Srgb>::scaled) return pack_scaled_rgba8<N>(interpolate<N>(a, b));
            else return pack_rgba8<N, Srgb>(interpolate<N>(a, b), slots.table, live);
        } else {
            return pack_rgba8<N, Srgb>(phong_color<N>(a, b, d, lights, live), slots.table, live);
        }
    }
}

// The same shading as linear RGB clamped to [0, 1] and not rounded, for a
// multisampled target (rasterize_samples.inl), whose samples are averaged
// before they are rounded. Slots as FragmentSlots<S, true> prepares them
// (colors not scaled).
template <int N, Shading S>
[[gnu::always_inline]] inline V3<simd::vfloat<N>> shade_linear(const FragmentSlots<S, true>& slots, const DrawRecord& d,
                                                               std::span<const ShadeLight> lights,
                                                               const PerspectivePlanes<N>& planes,
                                                               simd::vbool<N> live) {
    using F = simd::vfloat<N>;
    const float* a = slots.slots;
    V3<F> c;
    if constexpr (S == Shading::flat) {
        c = {F(a[0]), F(a[1]), F(a[2])};
    } else {
        const Barycentrics<N> b = perspective_barycentrics<N>(planes);
        if constexpr (S == Shading::gouraud) c = interpolate<N>(a, b);
        else c = phong_color<N>(a, b, d, lights, live);
    }
    return {saturate(c.x), saturate(c.y), saturate(c.z)};
}
