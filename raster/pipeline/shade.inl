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

// A multisampled target's words for linear colors in [0, 1]: 16-bit R | G
// << 16, and B (render_target.hpp, SampleTile).
template <int N>
struct SampleWords {
    simd::vint<N> red_green, blue;
};

template <int N>
[[gnu::always_inline]] inline SampleWords<N> sample_words(const V3<simd::vfloat<N>>& color) {
    const simd::vfloat<N> unorm(65535.0f);
    return {round_to_int(color.x * unorm) | (round_to_int(color.y * unorm) << 16), round_to_int(color.z * unorm)};
}

// A surface draw's fragments (rasterize.hpp, DrawRecord::surface): the
// linear colors and alpha, not clamped, and the lanes kept (live, less
// those the alpha test discards).
template <int N>
struct SurfaceColors {
    V3<simd::vfloat<N>> color;
    simd::vfloat<N> alpha;
    simd::vbool<N> kept;
};

// The same packed to RGBA8, as the single-sample target stores them.
template <int N>
struct SurfaceFragments {
    simd::vint<N> rgba;
    simd::vbool<N> kept;
};

// a0 + b1 (a1 - a0) + b2 (a2 - a0) of one scalar attribute.
template <int N>
simd::vfloat<N> interpolate1(const float* slot, const Barycentrics<N>& b) {
    using F = simd::vfloat<N>;
    return madd(b.b2, F(slot[2]), madd(b.b1, F(slot[1]), F(slot[0])));
}

template <int N>
V3<simd::vfloat<N>> rgb(const Texel<N>& t) {
    return {t.r, t.g, t.b};
}
template <int N>
V3<simd::vfloat<N>> operator*(const V3<simd::vfloat<N>>& a, const V3<simd::vfloat<N>>& b) {
    return {a.x * b.x, a.y * b.y, a.z * b.z};
}

// The texture coordinates' quad derivatives (sample.inl) at pixels (x, y),
// from the planes at each quad's top-left, top-right and bottom-left pixel
// centers: u/w, v/w and 1/w are affine, so this is exact for any pixel of
// the quad, covered or not, and the same on every ISA.
template <int N>
QuadDerivatives<N> quad_derivatives(const SetupTriangle& t, const float* uv, simd::vint<N> x, simd::vint<N> y) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    const F fx = to_float(x & I(~1)) + F(t.offset_x), fy = to_float(y & I(~1)) + F(t.offset_y);
    const F q = (F(t.inv_w.at_v0) + F(t.inv_w.dx) * fx) + F(t.inv_w.dy) * fy;
    const F b1 = (F(t.bary1_w.at_v0) + F(t.bary1_w.dx) * fx) + F(t.bary1_w.dy) * fy;
    const F b2 = (F(t.bary2_w.at_v0) + F(t.bary2_w.dx) * fx) + F(t.bary2_w.dy) * fy;
    // (u, v) where the planes have the values q, b1, b2.
    const auto at = [&](F qq, F bb1, F bb2) {
        const Barycentrics<N> b = perspective_barycentrics<N>({qq, bb1, bb2});
        return std::pair{interpolate1<N>(uv, b), interpolate1<N>(uv + 3, b)};
    };
    const auto [u00, v00] = at(q, b1, b2);
    const auto [u10, v10] = at(q + F(t.inv_w.dx), b1 + F(t.bary1_w.dx), b2 + F(t.bary2_w.dx));
    const auto [u01, v01] = at(q + F(t.inv_w.dy), b1 + F(t.bary1_w.dy), b2 + F(t.bary2_w.dy));
    return {u10 - u00, v10 - v00, u01 - u00, v01 - v00};
}

// The same from the lanes' own texture coordinates (u, v at their pixels,
// from `planes`), where a lane group holds the quads' pixels, so that their
// three points cost permutes instead of evaluations: 16 lanes are two
// block rows, whole quads; 8 lanes are one row, and the quads' other row
// is evaluated once, from the planes one row down (an even row) or up. The
// points are quad_derivatives', rounded apart (a pixel's own plane values
// instead of the top-left's plus a step). Other widths use quad_derivatives.
template <int N>
QuadDerivatives<N> group_quad_derivatives(const SetupTriangle& t, const float* uv, const PerspectivePlanes<N>& planes,
                                          simd::vfloat<N> u, simd::vfloat<N> v, simd::vint<N> x, simd::vint<N> y) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    if constexpr (N == 2 * block_size) {
        const I tl = I::load(block_lanes.index) & I(~(1 | block_size));
        const I tr = tl | I(1), bl = tl | I(block_size);
        const F u00 = permute(u, tl), v00 = permute(v, tl);
        return {permute(u, tr) - u00, permute(v, tr) - v00, permute(u, bl) - u00, permute(v, bl) - v00};
    } else if constexpr (N == block_size) {
        const simd::vbool<N> odd = I(0) < (y & I(1));
        const auto other = [&](F at, const PlaneEquation& p) { return at + select(odd, F(-p.dy), F(p.dy)); };
        const Barycentrics<N> b = perspective_barycentrics<N>(
            {other(planes.inv_w, t.inv_w), other(planes.bary1_w, t.bary1_w), other(planes.bary2_w, t.bary2_w)});
        const F u_other = interpolate1<N>(uv, b), v_other = interpolate1<N>(uv + 3, b);
        const F u_top = select(odd, u_other, u), v_top = select(odd, v_other, v);
        const F u_bottom = select(odd, u, u_other), v_bottom = select(odd, v, v_other);
        const I tl = I::load(block_lanes.index) & I(~1), tr = tl | I(1);
        const F u00 = permute(u_top, tl), v00 = permute(v_top, tl);
        return {permute(u_top, tr) - u00, permute(v_top, tr) - v00, permute(u_bottom, tl) - u00,
                permute(v_bottom, tl) - v00};
    } else {
        return quad_derivatives<N>(t, uv, x, y);
    }
}

// What a surface fragment's shading reads of its triangle, interpolated at
// its lane (surface_inputs), so that it can be shaded apart from the
// triangle (shade_queue.inl keeps these for several triangles' fragments).
// Every member is lanes of floats, so it travels as an array of them.
template <int N>
struct SurfaceInputs {
    // Phong: the world position and normal (not renormalized); Gouraud and
    // flat: the lighting's ambient + diffuse and specular parts.
    V3<simd::vfloat<N>> first, second;
    V3<simd::vfloat<N>> color;  // the vertex color
    simd::vfloat<N> alpha;      // the vertex alpha times the material's
    // Then what only maps read (surface_inputs_read: what a draw reads).
    simd::vfloat<N> u, v;
    QuadDerivatives<N> derivatives;  // zero unless a map is trilinear
};
template <int N>
inline constexpr int surface_input_count = sizeof(SurfaceInputs<N>) / sizeof(simd::vfloat<N>);

// f(i, member) for the i-th float lanes of `in`, in member order: how the
// queue moves them (a copy of the whole struct through memory, std::bit_cast,
// compiled to rep movs, a tenth of the rasterizer's time at AVX2).
template <class In, class Visit>
[[gnu::always_inline]] inline void visit_inputs(In& in, Visit&& f) {
    f(0, in.first.x), f(1, in.first.y), f(2, in.first.z), f(3, in.second.x), f(4, in.second.y), f(5, in.second.z);
    f(6, in.color.x), f(7, in.color.y), f(8, in.color.z), f(9, in.alpha), f(10, in.u), f(11, in.v);
    f(12, in.derivatives.du_dx), f(13, in.derivatives.dv_dx), f(14, in.derivatives.du_dy), f(15, in.derivatives.dv_dy);
}

inline bool has_trilinear_map(const SurfaceDraw& maps) {
    const auto trilinear = [](const Texture* map) { return map && map->filter == TextureFilter::trilinear; };
    return trilinear(maps.diffuse_map) || trilinear(maps.specular_map) || trilinear(maps.emission_map) ||
           trilinear(maps.alpha_map);
}
inline bool has_map(const SurfaceDraw& maps) {
    return maps.diffuse_map || maps.specular_map || maps.emission_map || maps.alpha_map;
}
// Which of SurfaceInputs' floats a draw's shading reads (bit i the i-th):
// the vertex color not when it is white, the texture coordinates only with
// a map, their derivatives only trilinear.
template <int N>
std::uint32_t surface_inputs_read(const SurfaceDraw& maps) {
    constexpr int lanes = sizeof(simd::vfloat<N>);
    const auto below = [](std::size_t offset) { return (std::uint32_t(1) << (offset / lanes)) - 1; };
    const std::uint32_t all = below(sizeof(SurfaceInputs<N>));
    std::uint32_t read = has_trilinear_map(maps) ? all
                         : has_map(maps)         ? below(offsetof(SurfaceInputs<N>, derivatives))
                                                 : below(offsetof(SurfaceInputs<N>, u));
    if (maps.white) read &= ~(below(offsetof(SurfaceInputs<N>, u)) & ~below(offsetof(SurfaceInputs<N>, color)));
    return read;
}

// A white draw's vertex color and alpha, which it does not queue.
template <int N>
void set_white(SurfaceInputs<N>& in, const SurfaceDraw& maps) {
    using F = simd::vfloat<N>;
    in.color = {F(1.0f), F(1.0f), F(1.0f)};
    in.alpha = F(maps.alpha);
}

template <int N, Shading S>
[[gnu::always_inline]] inline SurfaceInputs<N> surface_inputs(const SetupTriangle& t, const SurfaceSetup& surface,
                                                              const DrawRecord& d, const PerspectivePlanes<N>& planes,
                                                              simd::vint<N> x, simd::vint<N> y) {
    using F = simd::vfloat<N>;
    const SurfaceDraw& maps = d.maps;
    const Barycentrics<N> b = perspective_barycentrics<N>(planes);
    SurfaceInputs<N> in;
    in.u = interpolate1<N>(surface.uv, b);
    in.v = interpolate1<N>(surface.uv + 3, b);
    in.derivatives = {};
    if (has_trilinear_map(maps)) in.derivatives = group_quad_derivatives<N>(t, surface.uv, planes, in.u, in.v, x, y);
    // White: the same values (1 + b1 0 + b2 0 is 1).
    if (maps.white) {
        set_white<N>(in, maps);
    } else {
        in.color = {interpolate1<N>(surface.color, b), interpolate1<N>(surface.color + 3, b),
                    interpolate1<N>(surface.color + 6, b)};
        in.alpha = interpolate1<N>(surface.color + 9, b) * F(maps.alpha);
    }
    if constexpr (S == Shading::phong) {
        in.first = interpolate<N>(t.attributes, b);
        in.second = interpolate<N>(t.attributes + 9, b);
    } else if constexpr (S == Shading::gouraud) {
        in.first = interpolate<N>(t.attributes, b);
        in.second = interpolate<N>(surface.specular, b);
    } else {
        in.first = splat<F>(glm::vec3(t.attributes[0], t.attributes[1], t.attributes[2]));
        in.second = splat<F>(glm::vec3(surface.specular[0], surface.specular[1], surface.specular[2]));
    }
    return in;
}

// The surface path: I = emission * emission_map + A_D * m + S * specular_map,
// m the vertex color times the diffuse map, A_D and S the lighting's
// ambient + diffuse and specular parts (docs/textures.md): per pixel (Phong),
// interpolated from the vertices' (Gouraud) or the face's (flat). Alpha is
// the material's times the vertex color's, the diffuse map's and the alpha
// map's red; with mask, lanes below the cutoff are discarded.
template <int N, Shading S>
[[gnu::always_inline]] inline SurfaceColors<N> surface_colors(const SurfaceInputs<N>& in, const DrawRecord& d,
                                                              std::span<const ShadeLight> lights, simd::vbool<N> live) {
    using F = simd::vfloat<N>;
    const SurfaceDraw& maps = d.maps;
    V3<F> m = in.color;
    F alpha = in.alpha;
    if (maps.diffuse_map) {
        const Texel<N> texel = sample_texture<N>(*maps.diffuse_map, in.u, in.v, in.derivatives, live);
        m = m * rgb<N>(texel);
        alpha = alpha * texel.a;
    }
    if (maps.alpha_map) alpha = alpha * sample_texture<N>(*maps.alpha_map, in.u, in.v, in.derivatives, live).r;
    const simd::vbool<N> kept = maps.mask ? andnot(alpha < F(maps.alpha_cutoff), live) : live;
    if (!any(kept)) return {{}, {}, kept};

    V3<F> diffuse = in.first, specular = in.second;
    if constexpr (S == Shading::phong) {
        const V3<F> n = normalize(in.second);
        const V3<F> view = normalize(splat<F>(d.shade.eye) - in.first);
        diffuse = evaluate_lighting<N, true>(d.shade, lights, in.first, n, view, kept, &specular);
    }
    if (maps.specular_map)
        specular = specular * rgb<N>(sample_texture<N>(*maps.specular_map, in.u, in.v, in.derivatives, kept));
    V3<F> emission = splat<F>(d.shade.emission);
    if (maps.emission_map)
        emission = emission * rgb<N>(sample_texture<N>(*maps.emission_map, in.u, in.v, in.derivatives, kept));
    return {emission + diffuse * m + specular, alpha, kept};
}

// The same from the triangle, at the lanes' pixels (x, y).
template <int N, Shading S>
[[gnu::always_inline]] inline SurfaceColors<N> surface_colors(const SetupTriangle& t, const SurfaceSetup& surface,
                                                              const DrawRecord& d, std::span<const ShadeLight> lights,
                                                              const PerspectivePlanes<N>& planes, simd::vint<N> x,
                                                              simd::vint<N> y, simd::vbool<N> live) {
    return surface_colors<N, S>(surface_inputs<N, S>(t, surface, d, planes, x, y), d, lights, live);
}

// surface_colors packed for the single-sample target (a multisampled one,
// rasterize_samples.inl, keeps them linear for its resolve).
template <int N, Shading S, bool Srgb>
SurfaceFragments<N> shade_surface(const SetupTriangle& t, const SurfaceSetup& surface, const DrawRecord& d,
                                  std::span<const ShadeLight> lights, const PerspectivePlanes<N>& planes,
                                  simd::vint<N> x, simd::vint<N> y, simd::vbool<N> live) {
    const SurfaceColors<N> f = surface_colors<N, S>(t, surface, d, lights, planes, x, y, live);
    if (!any(f.kept)) return {simd::vint<N>(0), f.kept};
    const SrgbTable* table = Srgb ? &srgb_table() : nullptr;
    return {pack_rgba8<N, Srgb>(f.color, table, f.kept), f.kept};
}

// A blend draw's fragments over the single-sample target's pixels `dst`
// (packed RGBA8, straight alpha, sRGB-encoded if Srgb): both as
// premultiplied linear RGBA (the target's bytes decoded exactly, by table
// or / 255), dst = src_rgb a + dst (1 - a) and its alpha likewise, alpha
// divided out and the result encoded and rounded as any fragment is. So
// each blend rounds to 8 bits, as OpenGL blending into an RGBA8 (or, with
// sRGB, an SRGB8_ALPHA8) framebuffer does (docs/textures.md, "Transparency").
template <int N, bool Srgb>
simd::vint<N> blend_rgba8(const SurfaceColors<N>& f, simd::vint<N> dst, const SrgbTable* table) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    const I low8(0xff);
    const F a = saturate(f.alpha), unit(1.0f), to_unit(1.0f / 255.0f);
    const auto decoded = [&](I byte) {
        if constexpr (Srgb) return as_float(gather(srgb_decode8_table().bits, byte));
        else return to_float(byte) * to_unit;
    };
    const F keep = to_float((dst >> 24) & low8) * to_unit * (unit - a);  // dst alpha (1 - a)
    const F out_alpha = a + keep;
    const F inverse = select(out_alpha > F(0.0f), unit / out_alpha, F(0.0f));
    const auto over = [&](F src, I byte) { return (saturate(src) * a + decoded(byte) * keep) * inverse; };
    const V3<F> out{over(f.color.x, dst & low8), over(f.color.y, (dst >> 8) & low8),
                    over(f.color.z, (dst >> 16) & low8)};
    return (pack_rgba8<N, Srgb>(out, table, f.kept) & I(0x00ffffff)) | (round_to_int(out_alpha * F(255.0f)) << 24);
}

// The same over a multisampled target's samples (render_target.hpp,
// SampleTile): 16-bit premultiplied linear R, G, B and 1 - A, B and 1 - A
// in `b`; a background_sample holds `background`. No rounding but to 16
// bits per blend.
template <int N>
struct BlendSource {
    simd::vfloat<N> r, g, b;  // premultiplied by a, in 16-bit unorm units
    simd::vfloat<N> keep;     // 1 - a
};

template <int N>
BlendSource<N> blend_source(const SurfaceColors<N>& f) {
    using F = simd::vfloat<N>;
    const F a = saturate(f.alpha), scale = a * F(65535.0f);
    return {saturate(f.color.x) * scale, saturate(f.color.y) * scale, saturate(f.color.z) * scale, F(1.0f) - a};
}

template <int N>
void blend_samples(const BlendSource<N>& src, const ResolveBackground& background, std::uint32_t* rg, std::uint32_t* b,
                   simd::vbool<N> pass) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    const I low16(0xffff);
    const I red_green = I::load(reinterpret_cast<const std::int32_t*>(rg));
    const I blue = I::load(reinterpret_cast<const std::int32_t*>(b));
    // background_sample is -1 as an int32: the only word >= -1 and < 0.
    const simd::vbool<N> empty = andnot(blue >= I(0), blue >= I(-1));
    const auto dst = [&](I word, float bg) { return select(empty, F(bg), to_float(word & low16)); };
    const auto over = [&](F s, F d) { return round_to_int(min(s + d * src.keep, F(65535.0f))); };
    const F transmitted = select(empty, F((1.0f - background.alpha) * 65535.0f), to_float((blue >> 16) & low16));
    const I out_rg =
        over(src.r, dst(red_green, background.r)) | (over(src.g, dst(red_green >> 16, background.g)) << 16);
    const I out_b = over(src.b, dst(blue, background.b)) | (round_to_int(transmitted * src.keep) << 16);
    store_masked(rg, pass, out_rg);
    store_masked(b, pass, out_b);
}
