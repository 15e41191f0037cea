// Stage 4b with several samples per pixel (RendererConfig::samples > 1),
// written once over N-wide lanes like rasterize.inl, after which each
// pipeline/isa/*.cpp includes it. It draws into the tile's part of the
// frame's SampleBuffer (render_target.hpp) instead of the tile target.
//
// Coverage is decided per sample, at the standard offsets, which are whole
// 1/16 pixels: 16/256 in setup's fixed point, so E at a sample is exact.
// With c' = e00 - bias (setup.cpp, make_edge) = 256 c + f, f the fraction
// setup keeps, E at sample offset (ox, oy) of pixel (px, py) is
// floor((c' + 16 (a ox + b oy)) / 256) + a px + b py, the pixel's E plus a
// per-triangle constant per sample: the fill rule (the bias in c') holds at
// every sample as at the pixel center. A block's classification widens each
// edge's extremes by the samples' least and greatest constants, so a block
// inside all three edges at every sample (the common case in large
// triangles) takes no edge test at all, only the per-sample depth test. A
// small triangle's blocks are not classified where the one-sample kernel
// does not classify them (rasterize.inl, SmallEdges): each sample tests
// all three edges.
//
// Depth at a sample is the plane at the pixel center plus the plane's
// change to the sample, one float add, the same operations at every width.
// Shading runs once per pixel per triangle at the pixel center, for the
// pixels with a sample that passed, and its linear color, quantized to 16
// bits, goes to those samples. Small triangles' fragments in costly draws
// are queued for it with the samples they passed (shade_queue.inl), as at
// one sample.

// The standard offsets of Count samples (sample_offsets) as lanes,
// structure of arrays, padded to whole lane groups with copies of sample 0.
// Built at compile time, once per ISA and count.
template <int N, int Count>
struct SampleOffsetLanes {
    static constexpr int size = (Count + N - 1) / N * N;
    alignas(64) std::int32_t x[size], y[size];

    constexpr SampleOffsetLanes() : x{}, y{} {
        const std::span<const SampleOffset> offsets = sample_offsets(Count);
        for (int s = 0; s < size; ++s) {
            const SampleOffset o = offsets[std::size_t(s < Count ? s : 0)];
            x[s] = o.x;
            y[s] = o.y;
        }
    }
};
template <int N, int Count>
inline constexpr SampleOffsetLanes<N, Count> sample_offset_lanes{};

// A triangle's changes from the pixel center to each of its Count samples
// (a constant count, so the loops unroll), computed N samples at a time. A
// sample is inside edge k where the edge at its pixel's center is at least
// `inside[k][s]`, the change negated: one compare per sample and edge.
template <int N, int Count>
struct SampleTerms {
    static constexpr int size = SampleOffsetLanes<N, Count>::size;
    alignas(64) std::int32_t inside[3][size];  // of each edge function (exact), negated
    alignas(64) float depth[size];             // of the depth plane
    std::int32_t least[3], most[3];            // of each edge, over the samples

    explicit SampleTerms(const SetupTriangle& t) {
        using I = simd::vint<N>;
        using F = simd::vfloat<N>;
        const SampleOffsetLanes<N, Count>& offsets = sample_offset_lanes<N, Count>;
        for (int s = 0; s < size; s += N) {
            const I x = I::load(offsets.x + s), y = I::load(offsets.y + s);
            for (int k = 0; k < 3; ++k) {
                const EdgeFunction& e = t.edges[k];
                // floor((f + 16 u) / 256) = (u + f / 16) >> 4 for whole u
                // and 0 <= f < 256 (the low 4 bits of f never carry past a
                // multiple of 256): int32, as |a ox + b oy| < 2^28.
                const I change = (I(e.a) * x + I(e.b) * y + I(t.edge_fraction[k] >> 4)) >> 4;
                (I(0) - change).store(inside[k] + s);
            }
            const F unit(1.0f / 16.0f);
            (F(t.depth.dx) * (to_float(x) * unit) + F(t.depth.dy) * (to_float(y) * unit)).store(depth + s);
        }
        for (int k = 0; k < 3; ++k) {
            least[k] = most[k] = 0;
            for (int s = 0; s < Count; ++s) {
                least[k] = min_int(least[k], -inside[k][s]);
                most[k] = max_int(most[k], -inside[k][s]);
            }
        }
    }
};

// The per-sample form of rasterize_triangle (rasterize.inl), which says
// what is shared: block classification or a small triangle's walk
// without it (Small), the lazy terms of large triangles, the image-edge
// mask, Outputs. A blend draw (Blend, never in
// the outputs) writes no depth and blends into each sample that passed
// (blend_samples), in blocks it has composed first (render_target.hpp,
// SampleTile::composed).
//
// The extra outputs are the pixel center's, as at one sample: the center is
// none of the sample positions, so it has its own coverage (the edges at
// the center, with the same fill rule) and its own depth test against the
// OutputPlanes' center depth, and a surface draw's alpha test at the center
// is the one its shading runs anyway. A pixel whose center passes is shaded
// for that test even when none of its samples pass.
//
// A queued draw (Queue: neither blend, outputs nor alpha test) writes its
// sample depths at once and queues its fragments with their passing samples.
template <int N, Shading S, bool BlockTerms, bool Small, int Count, bool Surface, bool Outputs, bool Blend, bool Queue>
std::uint64_t rasterize_triangle_samples(const TileWork& work, const SetupTriangle& t, const DrawRecord& draw,
                                         [[maybe_unused]] const SurfaceSetup* surface,
                                         [[maybe_unused]] const OutputSetup* output, ShadeQueue<N>& queue) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    using M = simd::vbool<N>;
    constexpr int planes = plane_count<S, Surface>;

    const SampleTile& tile = *work.samples;
    constexpr int count = Count;
    const int x0 = max_int(t.min_x, work.x0), x1 = min_int(t.max_x + 1, work.x1);
    const int y0 = max_int(t.min_y, work.y0), y1 = min_int(t.max_y + 1, work.y1);
    if constexpr (Small)
        if (!edges_fit_int32(t, x0, y0))
            return rasterize_triangle_samples<N, S, false, false, Count, Surface, Outputs, Blend, Queue>(
                work, t, draw, surface, output, queue);
    const SampleTerms<N, Count> samples(t);
    [[maybe_unused]] const std::conditional_t<BlockTerms, LaneTerms<N, planes>, NoLaneTerms> terms(t);
    std::conditional_t<Small, SmallEdges<N>, BlockEdges> block_edges(t);
    if constexpr (!Small) {
        for (int k = 0; k < 3; ++k) {
            block_edges.least[k] += samples.least[k];
            block_edges.most[k] += samples.most[k];
        }
    }
    const FragmentSlots<S, true> slots(t);
    const std::span<const ShadeLight> lights = draw.shade.lights_in(work.lights);
    prepare_queue<N, S, true, Surface, Count>(queue, work, draw, Queue);
    std::uint64_t shaded = 0;
    // The edges a lane group tests: a small triangle's walk tests all three
    // (it classifies no block), the classified walk those crossing the block.
    [[maybe_unused]] EdgeAtBlock edges;
    const auto tested = [&] {
        if constexpr (Small) return 3;
        else return edges.count;
    };
    const auto edge_of = [&](int e) {
        if constexpr (Small) return e;
        else return edges.crossing[e];
    };
    for (int py = y0 & ~(block_size - 1); py < y1; py += block_size) {
        const int first = (max_int(y0 - py, 0) * block_size) / N * N;
        const int last = (min_int(y1 - py, block_size) * block_size + N - 1) / N * N;
        const int first_px = x0 & ~(block_size - 1);
        for (int px = first_px; px < x1; px += block_size) {
            if constexpr (Small) {
                block_edges.place(t, px, py, first / block_size);
            } else {
                if (!BlockTerms || px == first_px) block_edges.place(t, px, py);
                else block_edges.next_block();
                if (!block_edges.classify(edges)) continue;
            }
            const bool clipped = px + block_size > work.width || py + block_size > work.height;
            [[maybe_unused]] float at_block[planes];
            if constexpr (BlockTerms) terms.at_block(px, py, at_block);
            // A block first reached this frame has its samples cleared
            // (render_target.hpp, SampleTile): by the classified walk when
            // it classifies the block, by a small triangle's when a lane
            // group first reaches a sample, so that the blocks of its
            // bounds it does not reach stay as they are.
            const int bit = (py - tile.origin_y) / block_size * tile.blocks_side + (px - tile.origin_x) / block_size;
            const std::size_t block = std::size_t(bit) * std::size_t(count) * block_pixels;
            const auto reach_block = [&] {
                if ((*tile.live >> bit & 1) == 0) {
                    const F far(far_depth);
                    for (std::size_t k = 0; k < std::size_t(count) * block_pixels; k += N)
                        far.store(tile.depth + block + k);
                    *tile.live |= std::uint64_t(1) << bit;
                }
                *tile.touched |= std::uint64_t(1) << bit;
            };
            bool reached_block = !Small;
            if constexpr (!Small) reach_block();
            if constexpr (Blend) {
                if ((*tile.composed >> bit & 1) == 0) {
                    for (std::size_t i = block; i < block + std::size_t(count) * block_pixels; ++i)
                        if (!(tile.depth[i] < far_depth)) tile.b[i] = background_sample;
                    *tile.composed |= std::uint64_t(1) << bit;
                }
            }
            float* depth = tile.depth + block;
            std::uint32_t* rg = tile.rg + block;
            std::uint32_t* blue = tile.b + block;
            [[maybe_unused]] float* center_depth = nullptr;
            if constexpr (Outputs) center_depth = work.outputs->center_depth + work.outputs->center_block(px, py);
            for (int k = first; k < last; k += N) {
                const I lx = I::load(block_lanes.x + k), ly = I::load(block_lanes.y + k);
                M inside(true);
                if (clipped) inside = (I(px) + lx < I(work.width)) & (I(py) + ly < I(work.height));
                // The tested edges at the pixel centers of these lanes.
                I at_center[3];
                if constexpr (Small) {
                    for (int e = 0; e < 3; ++e) at_center[e] = block_edges.at[e];
                    block_edges.next_group();
                } else {
                    for (int e = 0; e < edges.count; ++e) {
                        const int edge = edges.crossing[e];
                        if constexpr (BlockTerms) at_center[e] = I(edges.value[e]) + I::load(terms.edge[edge] + k);
                        else at_center[e] = I(edges.value[e]) + (I(t.edges[edge].a) * lx + I(t.edges[edge].b) * ly);
                    }
                }
                // Lanes with no sample inside every tested edge (nor
                // their centers) have nothing to test: a small triangle's
                // bounds reach lane groups it does not cover.
                M reached = inside;
                for (int e = 0; e < tested(); ++e) reached = reached & (at_center[e] >= I(-samples.most[edge_of(e)]));
                if (!any(reached)) continue;
                if (!reached_block) {
                    reach_block();
                    reached_block = true;
                }
                F fx, fy;
                if constexpr (!BlockTerms) {
                    fx = to_float(I(px) + lx) + F(t.offset_x);
                    fy = to_float(I(py) + ly) + F(t.offset_y);
                }
                const auto plane = [&](int i) {
                    if constexpr (BlockTerms) return F(at_block[i]) + F::load(terms.plane[i] + k);
                    else return evaluate<N>(t.*plane_equations[i], fx, fy);
                };
                const F z_center = plane(0);
                M pass[Count];
                F z[Count];
                M shade(false);
                [[maybe_unused]] I passed(0);  // bit s for each lane's passing samples s (Queue)
                for (int s = 0; s < count; ++s) {
                    M covered = inside;
                    for (int e = 0; e < tested(); ++e)
                        covered = covered & (at_center[e] >= I(samples.inside[edge_of(e)][s]));
                    // Clamped as rasterize.inl clamps.
                    z[s] = min(max(z_center + F(samples.depth[s]), F(0.0f)), F(1.0f));
                    float* sample_depth = depth + std::size_t(s) * block_pixels + k;
                    pass[s] = covered & (z[s] < F::load(sample_depth));
                    // A surface draw's depth waits for its alpha test, but
                    // for a queued one's, which has none.
                    if constexpr (!Surface || Queue) store_masked(sample_depth, pass[s], z[s]);
                    if constexpr (Queue) passed = select(pass[s], passed | I(1 << s), passed);
                    shade = shade | pass[s];
                }
                M live = shade;
                [[maybe_unused]] M center(false);
                [[maybe_unused]] F z_clamped;
                if constexpr (Outputs) {
                    center = inside;
                    for (int e = 0; e < tested(); ++e) center = center & (at_center[e] >= I(0));
                    z_clamped = min(max(z_center, F(0.0f)), F(1.0f));
                    center = center & (z_clamped < F::load(center_depth + k));
                    live = live | center;
                }
                if (!any(live)) continue;
                PerspectivePlanes<N> perspective;
                if constexpr (planes > 1) perspective = {plane(1), plane(2), plane(3)};
                if constexpr (Queue) {
                    const I place = queue.push_group(std::int32_t(block) + k, passed);
                    enqueue<N, S, Surface>(queue, work, t, surface, draw, perspective, I(px) + lx, I(py) + ly, place,
                                           shade);
                    shaded += popcount_mask(bits(shade));
                    continue;
                }
                V3<F> color;
                if constexpr (Surface) {
                    const SurfaceColors<N> f =
                        surface_colors<N, S>(t, *surface, draw, lights, perspective, I(px) + lx, I(py) + ly, live);
                    if constexpr (Blend) {
                        const BlendSource<N> source = blend_source<N>(f);
                        for (int s = 0; s < count; ++s) {
                            const M blended = pass[s] & f.kept;
                            if (!any(blended)) continue;
                            const std::size_t at = std::size_t(s) * block_pixels + k;
                            blend_samples<N>(source, *work.background, rg + at, blue + at, blended);
                        }
                        shaded += popcount_mask(bits(f.kept));
                        continue;
                    }
                    for (int s = 0; s < count; ++s) {
                        pass[s] = pass[s] & f.kept;
                        store_masked(depth + std::size_t(s) * block_pixels + k, pass[s], z[s]);
                    }
                    shade = shade & f.kept;
                    if constexpr (Outputs) center = center & f.kept;
                    color = {saturate(f.color.x), saturate(f.color.y), saturate(f.color.z)};
                } else if (!Outputs || any(shade)) {
                    color = shade_linear<N, S>(slots, draw, lights, perspective, shade);
                }
                if constexpr (Outputs) {
                    if (any(center)) {
                        store_masked(center_depth + k, center, z_clamped);
                        store_outputs<N, S>(*work.outputs, output, draw.object_id, perspective, px, py, k, clipped,
                                            center);
                    }
                }
                if (!any(shade)) continue;
                const SampleWords<N> words = sample_words<N>(color);
                for (int s = 0; s < count; ++s) {
                    if (!any(pass[s])) continue;
                    store_masked(rg + std::size_t(s) * block_pixels + k, pass[s], words.red_green);
                    store_masked(blue + std::size_t(s) * block_pixels + k, pass[s], words.blue);
                }
                shaded += popcount_mask(bits(shade));
            }
        }
    }
    return shaded;
}

// Whether a small triangle's fragments are queued at several samples: as
// at one (queued_shading), but for the outputs (whose center test shades
// pixels no sample passed), Gouraud (whose linear color is cheaper than
// queuing it, sRGB or not) and fewer than 8 lanes (whose groups are
// fuller, so that the queue's second pass over the samples costs more than
// it saves: SSE4 sphere_262k at 16 samples 7% slower, docs/llvmpipe.md).
template <int N, Shading S, bool Surface, bool Outputs, bool Blend>
inline constexpr bool queued_samples = N >= 8 && !Outputs && !Blend && (Surface || S == Shading::phong);

template <int N, Shading S, int Count, bool Surface, bool Outputs, bool Blend>
std::uint64_t rasterize_counted_samples(const TileWork& work, const SetupTriangle& t, const DrawRecord& draw,
                                        const SurfaceSetup* surface, const OutputSetup* output, ShadeQueue<N>& queue) {
    if (rasterize_large(t))
        return rasterize_triangle_samples<N, S, true, false, Count, Surface, Outputs, Blend, false>(
            work, t, draw, surface, output, queue);
    constexpr bool small = small_edges<N, Blend>;
    if constexpr (queued_samples<N, S, Surface, Outputs, Blend>)
        if (queued_draw<Surface>(draw))
            return rasterize_triangle_samples<N, S, false, small, Count, Surface, Outputs, Blend, true>(
                work, t, draw, surface, output, queue);
    return rasterize_triangle_samples<N, S, false, small, Count, Surface, Outputs, Blend, false>(work, t, draw, surface,
                                                                                                 output, queue);
}

// The sample count is a template argument, so the per-sample loops unroll
// and their masks stay in registers.
template <int N, Shading S, bool Surface, bool Outputs, bool Blend = false>
std::uint64_t rasterize_shaded_samples(const TileWork& work, const SetupTriangle& t, const DrawRecord& draw,
                                       const SurfaceSetup* surface, const OutputSetup* output, ShadeQueue<N>& queue) {
    switch (work.samples->samples) {
        case 2:
            return rasterize_counted_samples<N, S, 2, Surface, Outputs, Blend>(work, t, draw, surface, output, queue);
        case 4:
            return rasterize_counted_samples<N, S, 4, Surface, Outputs, Blend>(work, t, draw, surface, output, queue);
        case 8:
            return rasterize_counted_samples<N, S, 8, Surface, Outputs, Blend>(work, t, draw, surface, output, queue);
        default:
            return rasterize_counted_samples<N, S, 16, Surface, Outputs, Blend>(work, t, draw, surface, output, queue);
    }
}

template <int N, Shading S>
std::uint64_t rasterize_shaded_samples(const TileWork& work, std::uint32_t index, const DrawRecord& draw,
                                       ShadeQueue<N>& queue) {
    const SetupTriangle& t = work.setup[index];
    const SurfaceSetup* surface = draw.surface ? work.surface + index : nullptr;
    if (draw.blend) return rasterize_shaded_samples<N, S, true, false, true>(work, t, draw, surface, nullptr, queue);
    if (work.outputs != nullptr && draw.outputs) {
        const OutputSetup* output = work.outputs->per_triangle() ? work.output_setup + index : nullptr;
        if (draw.surface) return rasterize_shaded_samples<N, S, true, true>(work, t, draw, surface, output, queue);
        return rasterize_shaded_samples<N, S, false, true>(work, t, draw, nullptr, output, queue);
    }
    if (draw.surface) return rasterize_shaded_samples<N, S, true, false>(work, t, draw, surface, nullptr, queue);
    return rasterize_shaded_samples<N, S, false, false>(work, t, draw, nullptr, nullptr, queue);
}

// rasterize_tile_lanes for a multisampled tile.
template <int N>
std::uint64_t rasterize_tile_samples_lanes(const TileWork& work) {
    std::uint64_t shaded = 0;
    ShadeQueue<N> queue;
    for (const std::uint32_t index : work.triangles) {
        const DrawRecord& draw = work.draws[work.setup[index].draw];
        switch (draw.shading) {
            case Shading::flat: shaded += rasterize_shaded_samples<N, Shading::flat>(work, index, draw, queue); break;
            case Shading::gouraud:
                shaded += rasterize_shaded_samples<N, Shading::gouraud>(work, index, draw, queue);
                break;
            case Shading::phong: shaded += rasterize_shaded_samples<N, Shading::phong>(work, index, draw, queue); break;
        }
    }
    shade_waiting(queue, work, true);
    return shaded;
}
