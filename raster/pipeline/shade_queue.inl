// Stage 5 for small triangles: their fragments packed into full lane groups
// before they are lit. A triangle of a dozen pixels reaches three or four
// lane groups of its 8x8 blocks with a few live lanes in each, so lighting
// them where they lie pays for the idle lanes too (docs/llvmpipe.md, "Lane
// packing"). The rasterizer (rasterize.inl) instead writes the depth of the
// passing lanes at once, interpolates what their lighting needs, and
// compresses them into this queue; the queue lights N at a time and
// scatters their colors. Included by rasterize.inl inside an ISA's
// namespace, after shade.inl.
//
// What stays exact: coverage and depth are written as before; each color is
// the same per-lane arithmetic as shading in place (the lighting's lane
// masks only skip work no live lane needs); and colors land in submission
// order (the queue keeps it, and scatter writes lanes in order), so the last
// fragment to pass a pixel's depth test still writes its color last. Nothing
// else reads the tile's colors while fragments wait: every draw that does
// not queue (and the tile's end) shades what is waiting first.
//
// A multisampled tile (rasterize_samples.inl) queues the same way, its
// sample depths written at once, but the colors' way back differs: a
// fragment's goes to each sample of its pixel that passed, and those are
// one sample's lanes apart. So the queue also keeps each lane group the
// rasterizer queued from (where it is, and the samples each lane passed),
// the lit colors are scattered to their group's lanes in a scratch copy,
// and then each group, in the order queued, writes its colors to its
// samples with the in-place kernel's masked stores: the same stores in
// the same order, so a sample keeps the last color to pass it. It lights
// everything waiting when full (the groups must all be written at once).
//
// Memory: one queue per tile being drawn, on its thread's stack: 17 arrays
// of 5 N floats and, for the groups, 3 of 5 N x N: 21 KB at 16 lanes;
// nothing is allocated.

// Whether a small triangle's fragments (rasterize_large) go through the
// queue: in a draw whose color costs more than the queue does (per-pixel
// Phong, sRGB-encoded Gouraud, a surface draw with maps: a surface draw
// without them pays more for its 10 queued inputs than it saves, 27% more
// at AVX2), but not for blending (which reads the colors under it) or the
// alpha test (a mask draw's depth waits for its shading).
template <Shading S, bool Srgb, bool Surface, bool Blend>
inline constexpr bool queued_shading = !Blend && (Surface || S == Shading::phong || (S == Shading::gouraud && Srgb));

template <bool Surface>
bool queued_draw(const DrawRecord& draw) {
    return !Surface || (!draw.maps.mask && has_map(draw.maps));
}

template <int N>
struct ShadeQueue {
    // Lit when this many wait: a few groups at once, so that moving the
    // remainder down is paid once per several groups.
    static constexpr int capacity = 4 * N;
    // Per fragment, a surface draw's SurfaceInputs; Phong's interpolated
    // world position and normal (not renormalized), or Gouraud's
    // interpolated color, in the first six or three.
    static constexpr int inputs = surface_input_count<N>;
    alignas(64) float input[inputs][capacity + N];
    // Index into the target's colors(), or (multisampled) into `lit_rg`
    // and `lit_b`: its lane of its group.
    alignas(64) std::int32_t pixel[capacity + N];
    int count = 0;
    std::uint32_t used = 0;  // the inputs the draw's fragments fill (bit i input[i]), set per draw
    const DrawRecord* draw = nullptr;
    // Multisampled: the lane groups queued from, in order, each with the
    // index of its first lane's sample 0 in the SampleTile's arrays and,
    // per lane, bit s for each sample s it passed; and the colors lit for
    // their lanes, as the SampleTile's words.
    alignas(64) std::int32_t passed[capacity + N][N];
    alignas(64) std::uint32_t lit_rg[capacity + N][N];
    alignas(64) std::uint32_t lit_b[capacity + N][N];
    std::int32_t group_at[capacity + N];
    int groups = 0;
    // Writes the groups' colors to their samples (null at one sample).
    void (*write_groups)(ShadeQueue&, const TileWork& work) = nullptr;
    // Lights the fragments [from, from + N) where `live` and writes their
    // colors; chosen by prepare_queue for the draw's kind.
    void (*shade)(ShadeQueue&, const TileWork& work, std::span<const ShadeLight> lights, int from,
                  simd::vbool<N> live) = nullptr;

    // The queued fragments' inputs in `live`, pixels `at`: a surface draw's
    // SurfaceInputs (those `used`), or else values[i] as input[i], all used.
    template <class Values>
    [[gnu::always_inline]] void push(const Values& values, simd::vint<N> at, simd::vbool<N> live) {
        // A local count and mask: the stores below might (as far as the
        // compiler knows) write the members.
        const int at_count = count;
        const std::uint32_t read = used;
        const auto store = [&](int i, simd::vfloat<N> value) { compress(value, live).store(input[i] + at_count); };
        if constexpr (std::is_same_v<Values, SurfaceInputs<N>>) {
            visit_inputs(values, [&](int i, simd::vfloat<N> value) {
                if (read >> i & 1) store(i, value);
            });
        } else {
            // Unrolled, so that `values` stays in registers.
            const auto each = [&]<std::size_t... I>(std::index_sequence<I...>) { (store(int(I), values[I]), ...); };
            each(std::make_index_sequence<std::extent_v<Values>>{});
        }
        compress(at, live).store(pixel + at_count);
        count = at_count + popcount_mask(bits(live));
    }
    // Multisampled: records the lane group at sample index `at` whose
    // lanes passed `samples`; returns its lanes' places in `lit_rg`.
    [[gnu::always_inline]] simd::vint<N> push_group(std::int32_t at, simd::vint<N> samples) {
        const int g = groups++;
        group_at[g] = at;
        samples.store(passed[g]);
        return simd::vint<N>(g * N) + simd::vint<N>::load(block_lanes.index);
    }
    bool full() const { return count >= capacity; }
};

// Phong: the lanes' position and normal lit as phong_color lights them.
template <int N>
[[gnu::always_inline]] inline V3<simd::vfloat<N>> queued_phong(const ShadeQueue<N>& q,
                                                               std::span<const ShadeLight> lights, int from,
                                                               simd::vbool<N> live) {
    using F = simd::vfloat<N>;
    const auto at = [&](int i) { return F::load(q.input[i] + from); };
    const V3<F> p{at(0), at(1), at(2)};
    const V3<F> n = normalize(V3<F>{at(3), at(4), at(5)});
    const V3<F> v = normalize(splat<F>(q.draw->shade.eye) - p);
    return evaluate_lighting<N>(q.draw->shade, lights, p, n, v, live);
}

template <int N, bool Srgb>
void shade_queued_phong(ShadeQueue<N>& q, const TileWork& work, std::span<const ShadeLight> lights, int from,
                        simd::vbool<N> live) {
    const SrgbTable* table = Srgb ? &srgb_table() : nullptr;
    const simd::vint<N> rgba = pack_rgba8<N, Srgb>(queued_phong<N>(q, lights, from, live), table, live);
    scatter(work.target->colors(), simd::vint<N>::load(q.pixel + from), rgba, live);
}

// Gouraud with sRGB: the lanes' interpolated colors encoded.
template <int N>
void shade_queued_gouraud(ShadeQueue<N>& q, const TileWork& work, std::span<const ShadeLight>, int from,
                          simd::vbool<N> live) {
    using F = simd::vfloat<N>;
    const V3<F> c{F::load(q.input[0] + from), F::load(q.input[1] + from), F::load(q.input[2] + from)};
    scatter(work.target->colors(), simd::vint<N>::load(q.pixel + from), pack_rgba8<N, true>(c, &srgb_table(), live),
            live);
}

// A surface draw's: surface_colors of the lanes' SurfaceInputs.
template <int N, Shading S>
[[gnu::always_inline]] inline SurfaceColors<N> queued_surface(const ShadeQueue<N>& q,
                                                              std::span<const ShadeLight> lights, int from,
                                                              simd::vbool<N> live) {
    using F = simd::vfloat<N>;
    SurfaceInputs<N> in;
    visit_inputs(in, [&](int i, F& value) { value = q.used >> i & 1 ? F::load(q.input[i] + from) : F(0.0f); });
    if (q.draw->maps.white) set_white<N>(in, q.draw->maps);
    return surface_colors<N, S>(in, *q.draw, lights, live);
}

template <int N, Shading S, bool Srgb>
void shade_queued_surface(ShadeQueue<N>& q, const TileWork& work, std::span<const ShadeLight> lights, int from,
                          simd::vbool<N> live) {
    const SurfaceColors<N> f = queued_surface<N, S>(q, lights, from, live);
    const SrgbTable* table = Srgb ? &srgb_table() : nullptr;
    scatter(work.target->colors(), simd::vint<N>::load(q.pixel + from), pack_rgba8<N, Srgb>(f.color, table, f.kept),
            f.kept);
}

// A multisampled tile's: the lanes' linear colors as sample words, to
// their places in their groups.
template <int N>
void scatter_lit(ShadeQueue<N>& q, int from, const V3<simd::vfloat<N>>& color, simd::vbool<N> live) {
    const SampleWords<N> words = sample_words<N>(color);
    const simd::vint<N> place = simd::vint<N>::load(q.pixel + from);
    scatter(&q.lit_rg[0][0], place, words.red_green, live);
    scatter(&q.lit_b[0][0], place, words.blue, live);
}

template <int N>
void shade_queued_phong_samples(ShadeQueue<N>& q, const TileWork&, std::span<const ShadeLight> lights, int from,
                                simd::vbool<N> live) {
    const V3<simd::vfloat<N>> c = queued_phong<N>(q, lights, from, live);
    scatter_lit<N>(q, from, {saturate(c.x), saturate(c.y), saturate(c.z)}, live);
}

template <int N, Shading S>
void shade_queued_surface_samples(ShadeQueue<N>& q, const TileWork&, std::span<const ShadeLight> lights, int from,
                                  simd::vbool<N> live) {
    const SurfaceColors<N> f = queued_surface<N, S>(q, lights, from, live);
    scatter_lit<N>(q, from, {saturate(f.color.x), saturate(f.color.y), saturate(f.color.z)}, f.kept);
}

// Each group's colors to the samples its lanes passed, in the order queued,
// as rasterize_triangle_samples stores them in place.
template <int N, int Count>
void write_sample_groups(ShadeQueue<N>& q, const TileWork& work) {
    using I = simd::vint<N>;
    for (int g = 0; g < q.groups; ++g) {
        const I samples = I::load(q.passed[g]);
        const I red_green = I::load(reinterpret_cast<const std::int32_t*>(q.lit_rg[g]));
        const I blue = I::load(reinterpret_cast<const std::int32_t*>(q.lit_b[g]));
        std::uint32_t* rg = work.samples->rg + q.group_at[g];
        std::uint32_t* b = work.samples->b + q.group_at[g];
        for (int s = 0; s < Count; ++s) {
            const simd::vbool<N> pass = I(0) < (samples & I(1 << s));
            store_masked(rg + s * block_pixels, pass, red_green);
            store_masked(b + s * block_pixels, pass, blue);
        }
    }
    q.groups = 0;
}

// Lights every whole group waiting, and with `all` (or multisampled) the
// rest too; a rest left waiting moves to the front.
template <int N>
void shade_waiting(ShadeQueue<N>& q, const TileWork& work, bool all) {
    if (q.count == 0) return;
    all = all || q.write_groups != nullptr;
    const std::span<const ShadeLight> lights = q.draw->shade.lights_in(work.lights);
    int from = 0;
    for (; from + N <= q.count; from += N) q.shade(q, work, lights, from, simd::vbool<N>(true));
    const int rest = q.count - from;
    if (rest == 0 || all) {
        if (rest != 0) q.shade(q, work, lights, from, simd::vint<N>::load(block_lanes.index) < simd::vint<N>(rest));
        q.count = 0;
        if (q.write_groups != nullptr) q.write_groups(q, work);
    } else {
        for (std::uint32_t m = q.used; m != 0; m &= m - 1) {
            const int i = __builtin_ctz(m);
            simd::vfloat<N>::load(q.input[i] + from).store(q.input[i]);
        }
        simd::vint<N>::load(q.pixel + from).store(q.pixel);
        q.count = rest;
    }
}

// Queues the lanes `pass` (pixels `at`) of triangle t with what their
// shading reads, interpolated, and lights the whole groups waiting once the
// queue is full.
template <int N, Shading S, bool Surface>
[[gnu::always_inline]] inline void enqueue(ShadeQueue<N>& q, const TileWork& work, const SetupTriangle& t,
                                           [[maybe_unused]] const SurfaceSetup* surface,
                                           [[maybe_unused]] const DrawRecord& draw, const PerspectivePlanes<N>& planes,
                                           [[maybe_unused]] simd::vint<N> x, [[maybe_unused]] simd::vint<N> y,
                                           simd::vint<N> at, simd::vbool<N> pass) {
    using F = simd::vfloat<N>;
    if constexpr (Surface) {
        q.push(surface_inputs<N, S>(t, *surface, draw, planes, x, y), at, pass);
    } else {
        const Barycentrics<N> b = perspective_barycentrics<N>(planes);
        // Phong's world position, Gouraud's color.
        const V3<F> c = interpolate<N>(t.attributes, b);
        if constexpr (S == Shading::phong) {
            const V3<F> n = interpolate<N>(t.attributes + 9, b);
            const F values[] = {c.x, c.y, c.z, n.x, n.y, n.z};
            q.push(values, at, pass);
        } else {
            const F values[] = {c.x, c.y, c.z};
            q.push(values, at, pass);
        }
    }
    if (q.full()) shade_waiting(q, work, false);
}

// Before a triangle: one that queues joins the fragments of its own draw
// (another draw's are lit first); one that does not has every waiting
// fragment lit before it draws. Count is the tile's samples per pixel.
template <int N, Shading S, bool Srgb, bool Surface, int Count = 1>
void prepare_queue(ShadeQueue<N>& q, const TileWork& work, const DrawRecord& draw, bool queued) {
    if (queued && q.draw == &draw) return;
    if (q.count != 0) shade_waiting(q, work, true);
    q.draw = queued ? &draw : nullptr;
    if (!queued) return;
    q.write_groups = Count > 1 ? &write_sample_groups<N, Count> : nullptr;
    q.used = Surface ? surface_inputs_read<N>(draw.maps) : S == Shading::phong ? 0x3f : 0x7;
    if constexpr (Count > 1) {
        if constexpr (Surface) q.shade = &shade_queued_surface_samples<N, S>;
        else if constexpr (S == Shading::phong) q.shade = &shade_queued_phong_samples<N>;
    } else if constexpr (Surface) {
        q.shade = &shade_queued_surface<N, S, Srgb>;
    } else if constexpr (S == Shading::phong) {
        q.shade = &shade_queued_phong<N, Srgb>;
    } else if constexpr (S == Shading::gouraud && Srgb) {
        q.shade = &shade_queued_gouraud<N>;
    }
}
