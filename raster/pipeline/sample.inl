// Texture sampling for N lanes of fragments, OpenGL's rules
// (docs/scene-format.md, "Textures and vertex colors"; the OpenGL 4.6 core
// specification, 8.14 "Texture Minification" and 8.14.2 "Coordinate
// Wrapping and Texel Selection"): GL_NEAREST, GL_LINEAR and
// GL_LINEAR_MIPMAP_LINEAR, with GL_REPEAT, GL_CLAMP_TO_EDGE and
// GL_MIRRORED_REPEAT per axis. Texels are linear RGBA (an sRGB image was
// decoded at load, texture.cpp), packed to 16 bits a channel, so a texel
// is one 64-bit load a lane, and GL_LINEAR's two texels of a row one
// 128-bit load where neither wraps.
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
[[gnu::always_inline]] inline Wrapped<N> wrap_coordinate(simd::vfloat<N> s, TextureWrap wrap) {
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

// Texel index i in [0, size) on a level `size` texels wide, for i in
// [-1, size) (wrap_below) or [0, size] (wrap_above): repeat wraps round,
// clamp and mirror (on a folded coordinate, where -1 and size are the
// mirror images of 0 and size - 1) clamp. GL_LINEAR's lower neighbour at
// x in [0, size] is in [-1, size) and its upper one in [0, size], so each
// needs one side.
template <int N>
simd::vint<N> wrap_below(simd::vint<N> i, int size, TextureWrap wrap) {
    using I = simd::vint<N>;
    return select(i < I(0), wrap == TextureWrap::repeat ? i + I(size) : I(0), i);
}

template <int N>
simd::vint<N> wrap_above(simd::vint<N> i, int size, TextureWrap wrap) {
    using I = simd::vint<N>;
    return select(i >= I(size), wrap == TextureWrap::repeat ? i - I(size) : I(size - 1), i);
}

// A level's texels: its packed RGBA16 (TextureLevel) as 32-bit words,
// two a texel.
inline const std::int32_t* level_words(const TextureLevel& level) {
    return reinterpret_cast<const std::int32_t*>(level.packed.data());
}

// A texel's two 32-bit words, red | green << 16 and blue | alpha << 16, for
// N lanes: in lane order, `a` the first word of each lane and `b` the
// second; or in pair order (math/simd, gather_pair_order), as the 64-bit
// loads leave them, each lane's two words side by side. The filters'
// arithmetic is the same on either, given weights in the same order, so
// GL_LINEAR's texels are filtered in pair order and only the result is
// put in lane order: one reorder a sample, not one for each texel read.
template <int N>
struct TexelWords {
    simd::vint<N> a, b;
};

// The texels at `index` (row-major, in range) of a level: one 64-bit load
// of each lane's RGBA16, in lane order or in pair order.
template <int N>
TexelWords<N> fetch_words(const std::int32_t* words, simd::vint<N> index) {
    TexelWords<N> w;
    gather_pairs(words, index, w.a, w.b);
    return w;
}

template <int N>
TexelWords<N> fetch_pairs(const std::int32_t* words, simd::vint<N> index) {
    TexelWords<N> w;
    gather_pair_order(words, index, w.a, w.b);
    return w;
}

// The texels at `index` and `index + 1` (both in range) in pair order, from
// one 128-bit load a lane.
template <int N>
void fetch_adjacent_pairs(const std::int32_t* words, simd::vint<N> index, TexelWords<N>& first, TexelWords<N>& second) {
    gather_adjacent_pair_order(words, index, first.a, first.b, second.a, second.b);
}

template <int N>
TexelWords<N> lane_order(const TexelWords<N>& pairs) {
    TexelWords<N> w;
    from_pair_order(pairs.a, pairs.b, w.a, w.b);
    return w;
}

// Their channels scaled to [0, 1]: the filters work on the words, so this
// is once a sample, not once for each of the eight texels trilinear reads.
template <int N>
Texel<N> unpack(const TexelWords<N>& w) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    const I low(0xffff);
    const F unit(1.0f / 65535.0f);
    return {to_float(w.a & low) * unit, to_float((w.a >> 16) & low) * unit, to_float(w.b & low) * unit,
            to_float((w.b >> 16) & low) * unit};
}

template <int N>
TexelWords<N> select(simd::vbool<N> m, const TexelWords<N>& p, const TexelWords<N>& q) {
    return {select(m, p.a, q.a), select(m, p.b, q.b)};
}

// A weight t in [0, 1) as t 65536 (0 to 65535) in both halves of each
// lane, as mulhi16 applies it to a texel word's two channels: for both
// words of a lane in lane order, or (pair_weights) in pair order.
template <int N>
TexelWords<N> lane_weights(simd::vint<N> t) {
    const simd::vint<N> w = t | (t << 16);
    return {w, w};
}

template <int N>
TexelWords<N> pair_weights(simd::vint<N> t) {
    TexelWords<N> w;
    to_pair_order(t | (t << 16), w.a, w.b);
    return w;
}

// p + (q - p) t on each 16-bit half, t from lane_weights: p - p t + q t with
// each product truncated, so t = 0 (or p = q) gives p exactly and the
// result stays in [0, 65535] (no half carries into the other); it is within
// one unit of the exact value.
template <int N>
simd::vint<N> lerp16(simd::vint<N> p, simd::vint<N> q, simd::vint<N> t) {
    return (p - mulhi16(p, t)) + mulhi16(q, t);
}

template <int N>
TexelWords<N> lerp16(const TexelWords<N>& p, const TexelWords<N>& q, const TexelWords<N>& t) {
    return {lerp16<N>(p.a, q.a, t.a), lerp16<N>(p.b, q.b, t.b)};
}

// The nearest texel's index at x in [0, size] on a wrapped axis: floor(x),
// or on a folded one (mirror) the mirror image of the unfolded index,
// ceil(x) - 1, which differs where x is a texel edge.
template <int N>
simd::vint<N> nearest_index(simd::vfloat<N> x, simd::vbool<N> folded, int size, TextureWrap wrap) {
    using I = simd::vint<N>;
    const I i = select(folded, I(-1) - floor_to_int<N>(-x), floor_to_int<N>(x));
    return wrap_above<N>(wrap_below<N>(i, size, wrap), size, wrap);
}

// GL_NEAREST on one level, at wrapped coordinates (s, t).
template <int N>
Texel<N> sample_nearest(const Texture& texture, const TextureLevel& level, const Wrapped<N>& s, const Wrapped<N>& t) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    const I i = nearest_index<N>(s.s * F(float(level.width)), s.folded, level.width, texture.wrap_s);
    const I j = nearest_index<N>(t.s * F(float(level.height)), t.folded, level.height, texture.wrap_t);
    return unpack<N>(fetch_words<N>(level_words(level), j * I(level.width) + i));
}

// GL_LINEAR's four texels on one level, read, with the weights of the
// upper ones (in 16-bit units), all in pair order: gathered apart from
// their filtering so that trilinear issues both levels' loads before it
// waits on any.
template <int N>
struct LinearTaps {
    TexelWords<N> t00, t10, t01, t11;
    TexelWords<N> alpha, beta;
};

template <int N>
[[gnu::always_inline]] inline LinearTaps<N> linear_taps(const Texture& texture, const TextureLevel& level,
                                                        const Wrapped<N>& s, const Wrapped<N>& t) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    // Texel centers at (i + 0.5) / size: the four around (x, y), from x - 0.5
    // in 16.16 fixed point (sides up to 8192: below 2^29), whose integer
    // part is the lower texel and whose fraction the upper ones' weight.
    const auto fixed = [](F c, int size) { return round_to_int(c * F(float(size) * 65536.0f) - F(32768.0f)); };
    const I xf = fixed(s.s, level.width), yf = fixed(t.s, level.height);
    const I i0 = xf >> 16, j0 = yf >> 16;
    const I ia = wrap_below<N>(i0, level.width, texture.wrap_s);
    const I ib = wrap_above<N>(i0 + I(1), level.width, texture.wrap_s);
    const I ra = wrap_below<N>(j0, level.height, texture.wrap_t) * I(level.width);
    const I rb = wrap_above<N>(j0 + I(1), level.height, texture.wrap_t) * I(level.width);
    const std::int32_t* words = level_words(level);
    LinearTaps<N> taps;
    taps.alpha = pair_weights<N>(xf & I(0xffff));
    taps.beta = pair_weights<N>(yf & I(0xffff));
    if (!any((i0 < I(0)) | (i0 >= I(level.width - 1)))) {
        // No lane's two columns wrap round the row: each row's two texels
        // are side by side in `packed`, one 128-bit load.
        fetch_adjacent_pairs<N>(words, ra + ia, taps.t00, taps.t10);
        fetch_adjacent_pairs<N>(words, rb + ia, taps.t01, taps.t11);
    } else {
        taps.t00 = fetch_pairs<N>(words, ra + ia);
        taps.t10 = fetch_pairs<N>(words, ra + ib);
        taps.t01 = fetch_pairs<N>(words, rb + ia);
        taps.t11 = fetch_pairs<N>(words, rb + ib);
    }
    return taps;
}

// GL_LINEAR of the taps, in 16-bit fixed point on the texel words (in
// pair order).
template <int N>
[[gnu::always_inline]] inline TexelWords<N> filter(const LinearTaps<N>& taps) {
    return lerp16<N>(lerp16<N>(taps.t00, taps.t10, taps.alpha), lerp16<N>(taps.t01, taps.t11, taps.alpha), taps.beta);
}

// Bilinear samples where each live lane has its own level (`level`, in
// range): once per distinct level among the live lanes, in lane order.
template <int N>
TexelWords<N> sample_levels(const Texture& texture, simd::vint<N> level, const Wrapped<N>& s, const Wrapped<N>& t,
                            simd::vbool<N> live, int lo, int hi) {
    using I = simd::vint<N>;
    const auto at = [&](int l) {
        return lane_order<N>(filter<N>(linear_taps<N>(texture, texture.levels[std::size_t(l)], s, t)));
    };
    TexelWords<N> out = at(lo);
    for (int l = lo + 1; l <= hi; ++l) {
        const auto here = andnot(level < I(l), level < I(l + 1));
        if (!any(here & live)) continue;
        out = select<N>(here, at(l), out);
    }
    return out;
}

// The least and greatest of the live lanes' levels (0 if none is live).
struct LevelRange {
    int lo, hi;
};

template <int N>
LevelRange level_range(simd::vint<N> level, simd::vbool<N> live) {
    using I = simd::vint<N>;
    std::uint32_t m = bits(live);
    if (m == 0) return {0, 0};
    alignas(64) std::int32_t levels[N];
    level.store(levels);
    LevelRange r{levels[__builtin_ctz(m)], levels[__builtin_ctz(m)]};
    // Usually every live lane has the first one's level.
    if (!any(live & ((level < I(r.lo)) | (level >= I(r.lo + 1))))) return r;
    for (; m != 0; m &= m - 1) {
        const int l = levels[__builtin_ctz(m)];
        r.lo = min_int(r.lo, l);
        r.hi = max_int(r.hi, l);
    }
    return r;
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
    if (texture.filter == TextureFilter::nearest) return sample_nearest<N>(texture, texture.levels[0], s, t);
    if (texture.filter == TextureFilter::bilinear || last == 0)
        return unpack<N>(lane_order<N>(filter<N>(linear_taps<N>(texture, texture.levels[0], s, t))));
    const F w(float(texture.levels[0].width)), h(float(texture.levels[0].height));
    const F xu = d.du_dx * w, xv = d.dv_dx * h, yu = d.du_dy * w, yv = d.dv_dy * h;
    const F rho2 = max(madd(xu, xu, xv * xv), madd(yu, yu, yv * yv));
    // 0.5 log2(rho^2) = log2(rho); rho^2 below 1 (or 0, or NaN) is level 0.
    const F lambda = min(F(0.5f) * log2(max(rho2, F(1.0f))), F(float(last)));
    // lambda in 16.16 fixed point (at most 13 here): the level and the
    // next one's weight.
    const I fixed = round_to_int(lambda * F(65536.0f));
    const I level = fixed >> 16, fraction = fixed & I(0xffff);
    const auto blended = live & (I(0) < fraction);
    const LevelRange range = level_range<N>(level, live);
    const int lo = range.lo, hi = range.hi;
    if (lo == hi) {
        // Every live lane on one level (the usual case): both levels'
        // texels are gathered before either is filtered.
        const LinearTaps<N> near = linear_taps<N>(texture, texture.levels[std::size_t(lo)], s, t);
        if (!any(blended)) return unpack<N>(lane_order<N>(filter<N>(near)));
        const LinearTaps<N> next = linear_taps<N>(texture, texture.levels[std::size_t(min_int(lo + 1, last))], s, t);
        return unpack<N>(lane_order<N>(lerp16<N>(filter<N>(near), filter<N>(next), pair_weights<N>(fraction))));
    }
    const TexelWords<N> near = sample_levels<N>(texture, level, s, t, live, lo, hi);
    if (!any(blended)) return unpack<N>(near);
    const I next = select(level < I(last), level + I(1), I(last));
    const TexelWords<N> far =
        sample_levels<N>(texture, next, s, t, blended, min_int(lo + 1, last), min_int(hi + 1, last));
    return unpack<N>(lerp16<N>(near, far, lane_weights<N>(fraction)));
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
