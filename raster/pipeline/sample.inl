// Texture sampling for N lanes of fragments, OpenGL's rules
// (docs/scene-format.md, "Textures and vertex colors"; the OpenGL 4.6 core
// specification, 8.14 "Texture Minification" and 8.14.2 "Coordinate
// Wrapping and Texel Selection"): GL_NEAREST, GL_LINEAR and
// GL_LINEAR_MIPMAP_LINEAR, with GL_REPEAT, GL_CLAMP_TO_EDGE and
// GL_MIRRORED_REPEAT per axis. Texels are linear RGBA (an sRGB image was
// decoded at load, texture.cpp), packed to 16 bits a channel, so a texel
// is one 64-bit load a lane.
// Included by rasterize.inl inside an ISA's namespace, before shade.inl.

template <int N>
struct Texel {
    simd::vfloat<N> r, g, b, a;
};

// floor(x) as an integer, for |x| < 2^31: round_to_int, one down where
// that rounded up.
template <int N>
simd::vint<N> floor_to_int(simd::vfloat<N> x) {
    using I = simd::vint<N>;
    const I t = round_to_int(x);
    return t - select(to_float(t) > x, I(1), I(0));
}

// A texture coordinate with its wrap mode applied, so that texel selection
// works in [0, 1] (mirror, clamp) or [0, 1) (repeat): repeat takes the
// fraction, mirror folds [1, 2) back onto (0, 1] (`folded` those lanes),
// clamp clamps. The coordinate is first clamped to +-2^22 (a float there
// has no fraction to repeat), which also turns NaN into a finite value.
template <int N>
struct Wrapped {
    simd::vfloat<N> s;
    simd::vbool<N> folded;
};

template <int N>
Wrapped<N> wrap_coordinate(simd::vfloat<N> s, TextureWrap wrap) {
    using F = simd::vfloat<N>;
    constexpr float limit = 4194304.0f;
    s = max(min(F(limit), s), F(-limit));
    switch (wrap) {
        case TextureWrap::repeat: return {s - to_float(floor_to_int<N>(s)), simd::vbool<N>(false)};
        case TextureWrap::clamp: return {max(min(F(1.0f), s), F(0.0f)), simd::vbool<N>(false)};
        case TextureWrap::mirror: {
            const F t = s - F(2.0f) * to_float(floor_to_int<N>(s * F(0.5f)));
            return {min(t, F(2.0f) - t), t > F(1.0f)};
        }
    }
    return {s, simd::vbool<N>(false)};
}

// Texel index i in [0, size) on a level `size` texels wide for index i in
// [-1, size]: repeat wraps round, clamp and mirror (on a folded coordinate,
// where -1 and size are the mirror images of 0 and size - 1) clamp.
template <int N>
simd::vint<N> wrap_index(simd::vint<N> i, int size, TextureWrap wrap) {
    using I = simd::vint<N>;
    if (wrap == TextureWrap::repeat) return select(i < I(0), i + I(size), select(i >= I(size), i - I(size), i));
    return select(i < I(0), I(0), select(i >= I(size), I(size - 1), i));
}

// The texels at (i, j) of `level` (its indices in range): one 64-bit
// gather of its packed RGBA16 (TextureLevel).
template <int N>
Texel<N> fetch(const TextureLevel& level, simd::vint<N> i, simd::vint<N> j) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    const auto* words = reinterpret_cast<const std::int32_t*>(level.packed.data());
    I rg, ba;
    gather_pairs(words, j * I(level.width) + i, rg, ba);
    const I low(0xffff);
    const F scale(1.0f / 65535.0f);
    return {to_float(rg & low) * scale, to_float((rg >> 16) & low) * scale, to_float(ba & low) * scale,
            to_float((ba >> 16) & low) * scale};
}

template <int N>
Texel<N> lerp(const Texel<N>& p, const Texel<N>& q, simd::vfloat<N> t) {
    return {madd(q.r - p.r, t, p.r), madd(q.g - p.g, t, p.g), madd(q.b - p.b, t, p.b), madd(q.a - p.a, t, p.a)};
}

template <int N>
Texel<N> select(simd::vbool<N> m, const Texel<N>& p, const Texel<N>& q) {
    return {select(m, p.r, q.r), select(m, p.g, q.g), select(m, p.b, q.b), select(m, p.a, q.a)};
}

// The nearest texel's index at x in [0, size] on a wrapped axis: floor(x),
// or on a folded one (mirror) the mirror image of the unfolded index,
// ceil(x) - 1, which differs where x is a texel edge.
template <int N>
simd::vint<N> nearest_index(simd::vfloat<N> x, simd::vbool<N> folded, int size, TextureWrap wrap) {
    using I = simd::vint<N>;
    const I i = select(folded, I(-1) - floor_to_int<N>(-x), floor_to_int<N>(x));
    return wrap_index<N>(i, size, wrap);
}

// GL_NEAREST or GL_LINEAR on one level, at wrapped coordinates (s, t).
template <int N>
Texel<N> sample_level(const Texture& texture, const TextureLevel& level, const Wrapped<N>& s, const Wrapped<N>& t,
                      bool linear) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    const F x = s.s * F(float(level.width)), y = t.s * F(float(level.height));
    if (!linear) {
        return fetch<N>(level, nearest_index<N>(x, s.folded, level.width, texture.wrap_s),
                        nearest_index<N>(y, t.folded, level.height, texture.wrap_t));
    }
    // Texel centers at (i + 0.5) / size: the four around (x, y) and the
    // weights of the upper ones.
    const F xc = x - F(0.5f), yc = y - F(0.5f);
    const I i0 = floor_to_int<N>(xc), j0 = floor_to_int<N>(yc);
    const F alpha = xc - to_float(i0), beta = yc - to_float(j0);
    const I ia = wrap_index<N>(i0, level.width, texture.wrap_s);
    const I ib = wrap_index<N>(i0 + I(1), level.width, texture.wrap_s);
    const I ja = wrap_index<N>(j0, level.height, texture.wrap_t);
    const I jb = wrap_index<N>(j0 + I(1), level.height, texture.wrap_t);
    const Texel<N> low = lerp<N>(fetch<N>(level, ia, ja), fetch<N>(level, ib, ja), alpha);
    const Texel<N> high = lerp<N>(fetch<N>(level, ia, jb), fetch<N>(level, ib, jb), alpha);
    return lerp<N>(low, high, beta);
}

// Bilinear samples where each live lane has its own level (`level`, in
// range): once per distinct level among the live lanes, usually one or two.
template <int N>
Texel<N> sample_levels(const Texture& texture, simd::vint<N> level, const Wrapped<N>& s, const Wrapped<N>& t,
                       simd::vbool<N> live) {
    using I = simd::vint<N>;
    alignas(64) std::int32_t levels[N];
    level.store(levels);
    int lo = std::numeric_limits<int>::max(), hi = 0;
    for (std::uint32_t m = bits(live); m != 0; m &= m - 1) {
        const int l = levels[__builtin_ctz(m)];
        lo = min_int(lo, l);
        hi = max_int(hi, l);
    }
    if (lo > hi) lo = hi = 0;
    Texel<N> out = sample_level<N>(texture, texture.levels[std::size_t(lo)], s, t, true);
    for (int l = lo + 1; l <= hi; ++l) {
        const auto here = andnot(level < I(l), level < I(l + 1));
        if (!any(here & live)) continue;
        out = select<N>(here, sample_level<N>(texture, texture.levels[std::size_t(l)], s, t, true), out);
    }
    return out;
}

// The texture coordinates' screen derivatives of a 2x2 pixel quad (the
// spec's coarse derivatives: x from its top-left and top-right pixels, y
// from its top-left and bottom-left), in coordinate units per pixel.
template <int N>
struct QuadDerivatives {
    simd::vfloat<N> du_dx, dv_dx, du_dy, dv_dy;
};

// Sample of `texture` at (u, v) for the live lanes; `d` is used by
// trilinear filtering only. lambda = log2(rho), rho the longer of the two
// derivative vectors in level-0 texels, clamped to the chain: level
// floor(lambda) and the next blended by its fraction. lambda <= 0 is
// magnification, GL_LINEAR on level 0 (as lambda clamped to 0 gives).
template <int N>
Texel<N> sample_texture(const Texture& texture, simd::vfloat<N> u, simd::vfloat<N> v, const QuadDerivatives<N>& d,
                        simd::vbool<N> live) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    const Wrapped<N> s = wrap_coordinate<N>(u, texture.wrap_s), t = wrap_coordinate<N>(v, texture.wrap_t);
    const int last = int(texture.levels.size()) - 1;
    if (texture.filter != TextureFilter::trilinear || last == 0)
        return sample_level<N>(texture, texture.levels[0], s, t, texture.filter != TextureFilter::nearest);
    const F w(float(texture.levels[0].width)), h(float(texture.levels[0].height));
    const F xu = d.du_dx * w, xv = d.dv_dx * h, yu = d.du_dy * w, yv = d.dv_dy * h;
    const F rho2 = max(madd(xu, xu, xv * xv), madd(yu, yu, yv * yv));
    // 0.5 log2(rho^2) = log2(rho); rho^2 below 1 (or 0, or NaN) is level 0.
    const F lambda = min(F(0.5f) * log2(max(rho2, F(1.0f))), F(float(last)));
    const I level = floor_to_int<N>(lambda);
    const F fraction = lambda - to_float(level);
    const Texel<N> near = sample_levels<N>(texture, level, s, t, live);
    const auto blended = live & (fraction > F(0.0f));
    if (!any(blended)) return near;
    const I next = select(level < I(last), level + I(1), I(last));
    return lerp<N>(near, sample_levels<N>(texture, next, s, t, blended), fraction);
}

// sample_texture at each of `points`, N at a time (Backend::sample_texture).
template <int N>
void sample_texture_lanes(const Texture& texture, std::span<const TexturePoint> points, std::span<glm::vec4> out) {
    using F = simd::vfloat<N>;
    alignas(64) float in[6][N];
    alignas(64) float texel[4][N];
    for (std::size_t first = 0; first < points.size(); first += N) {
        const std::size_t count = points.size() - first < std::size_t(N) ? points.size() - first : std::size_t(N);
        for (std::size_t k = 0; k < std::size_t(N); ++k) {
            const TexturePoint& p = points[first + (k < count ? k : 0)];
            const float values[6] = {p.u, p.v, p.du_dx, p.dv_dx, p.du_dy, p.dv_dy};
            for (int c = 0; c < 6; ++c) in[c][k] = values[c];
        }
        const QuadDerivatives<N> d{F::load(in[2]), F::load(in[3]), F::load(in[4]), F::load(in[5])};
        const Texel<N> t = sample_texture<N>(texture, F::load(in[0]), F::load(in[1]), d, simd::vbool<N>(true));
        t.r.store(texel[0]);
        t.g.store(texel[1]);
        t.b.store(texel[2]);
        t.a.store(texel[3]);
        for (std::size_t k = 0; k < count; ++k) out[first + k] = {texel[0][k], texel[1][k], texel[2][k], texel[3][k]};
    }
}
