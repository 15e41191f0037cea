// The depth-only rasterizer of shadow maps (shadow_map.hpp), written once
// over N-wide lanes and included by each pipeline/isa/*.cpp after
// rasterize.inl, whose block classification (BlockEdges) and plane
// evaluation it shares: the same coverage, fill rule and float operations,
// with no attribute planes, shading or color. A texel keeps the least
// depth, so the result does not depend on the order of the triangles.
// Large triangles (rasterize_large) take their edges and planes from block
// terms (LaneTerms) as the color pass does; the choice depends on the
// triangle alone, so every ISA and thread count computes the same bits.
// Small plain ones step their edges over the lane groups (SmallEdges) where
// those fit int32 and a lane group is whole block rows, as the color pass
// does: the same integers at every texel as BlockEdges, without its block
// classification or per-lane multiplies.
// Blocks inside every edge store min(z, stored) with no coverage test or
// branch; the lane groups of the others blend and store whole, a small
// triangle's with no branch on coverage.
// A masked caster's triangles (DepthTileWork::mask) also take the color
// pass's alpha test, with the same planes, quad derivatives and sampling,
// at the texels whose depth passes; a plain caster's never reach that code.

// The alpha test of a masked caster's texels at (x, y) of the map: the lanes
// of `pass` whose alpha, the material's times the vertex color's, the
// diffuse map's and the alpha map's red (shade.inl, surface_colors), is at
// least the cutoff. The barycentrics and texture coordinates take an IEEE
// division and separate multiplies and adds, not rcp and madd as the color
// pass does, so every ISA samples at the same (u, v): with nearest
// filtering the map stays bit-identical across ISAs.
template <int N>
simd::vbool<N> alpha_kept(const SetupTriangle& t, const SurfaceSetup& surface, const SurfaceDraw& maps, simd::vint<N> x,
                          simd::vint<N> y, simd::vbool<N> pass) {
    using F = simd::vfloat<N>;
    const F fx = to_float(x) + F(t.offset_x), fy = to_float(y) + F(t.offset_y);
    const F w = F(1.0f) / evaluate<N>(t.inv_w, fx, fy);
    const Barycentrics<N> b{evaluate<N>(t.bary1_w, fx, fy) * w, evaluate<N>(t.bary2_w, fx, fy) * w};
    const auto at = [&](const float* slot) { return (F(slot[0]) + b.b1 * F(slot[1])) + b.b2 * F(slot[2]); };
    const F u = at(surface.uv), v = at(surface.uv + 3);
    QuadDerivatives<N> derivatives{};
    const auto trilinear = [](const Texture* map) { return map && map->filter == TextureFilter::trilinear; };
    if (trilinear(maps.diffuse_map) || trilinear(maps.alpha_map))
        derivatives = quad_derivatives<N>(t, surface.uv, x, y);
    F alpha = at(surface.color + 9) * F(maps.alpha);
    if (maps.diffuse_map) alpha = alpha * sample_texture<N>(*maps.diffuse_map, u, v, derivatives, pass).a;
    if (maps.alpha_map) alpha = alpha * sample_texture<N>(*maps.alpha_map, u, v, derivatives, pass).r;
    return andnot(alpha < F(maps.alpha_cutoff), pass);
}

template <int N, bool Perspective, bool BlockTerms, bool Masked, bool Small = false>
std::uint64_t rasterize_depth_triangle(const DepthTileWork& work, const SetupTriangle& t,
                                       [[maybe_unused]] const SurfaceSetup* surface) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    using M = simd::vbool<N>;
    // The plane read: depth (directional) or 1/w (spot), plane_equations' order.
    constexpr int plane = Perspective ? 1 : 0;
    std::uint64_t written = 0;
    const int x0 = max_int(t.min_x, work.x0), x1 = min_int(t.max_x + 1, work.x1);
    const int y0 = max_int(t.min_y, work.y0), y1 = min_int(t.max_y + 1, work.y1);
    if constexpr (Small)
        if (!edges_fit_int32(t, x0, y0))
            return rasterize_depth_triangle<N, Perspective, false, Masked, false>(work, t, surface);
    [[maybe_unused]] const std::conditional_t<BlockTerms, LaneTerms<N, plane + 1>, NoLaneTerms> terms(t);
    std::conditional_t<Small, SmallEdges<N>, BlockEdges> block_edges(t);
    for (int py = y0 & ~(block_size - 1); py < y1; py += block_size) {
        // Only the lane groups holding rows of the triangle's bounds.
        const int first = (max_int(y0 - py, 0) * block_size) / N * N;
        const int last = (min_int(y1 - py, block_size) * block_size + N - 1) / N * N;
        const int first_px = x0 & ~(block_size - 1);
        for (int px = first_px; px < x1; px += block_size) {
            [[maybe_unused]] EdgeAtBlock edges;
            if constexpr (Small) {
                block_edges.place(t, px, py, first / block_size);
            } else {
                if (!BlockTerms || px == first_px) block_edges.place(t, px, py);
                else block_edges.next_block();
                if (!block_edges.classify(edges)) continue;
            }
            [[maybe_unused]] float at_block[plane + 1];
            if constexpr (BlockTerms) terms.at_block(px, py, at_block);
            const bool clipped = px + block_size > work.size || py + block_size > work.size;
            float* depth = work.texels + (std::size_t((py - work.y0) / block_size) * std::size_t(work.blocks_x) +
                                          std::size_t((px - work.x0) / block_size)) *
                                             block_pixels;
            const auto depth_at = [&](int k) {
                F value;
                if constexpr (BlockTerms) {
                    value = F(at_block[plane]) + F::load(terms.plane[plane] + k);
                } else {
                    const F fx = to_float(I(px) + I::load(block_lanes.x + k)) + F(t.offset_x);
                    const F fy = to_float(I(py) + I::load(block_lanes.y + k)) + F(t.offset_y);
                    value = evaluate<N>(t.*plane_equations[plane], fx, fy);
                }
                F z = value;
                if constexpr (Perspective) z = (F(1.0f) / value - F(work.near)) / F(work.range);
                // Clamped to [0, 1] as the color pass clamps (rasterize.inl).
                return min(max(z, F(0.0f)), F(1.0f));
            };
            if (!Masked && !Small && edges.count == 0 && !clipped) {
                // Inside every edge: no coverage test, no branch, and an
                // unmasked store of min(z, stored), which is z where z is
                // less and the stored bits elsewhere, as the masked store.
                for (int k = first; k < last; k += N) {
                    const F z = depth_at(k), stored = F::load(depth + k);
                    written += popcount_mask(bits(z < stored));
                    min(z, stored).store(depth + k);
                }
                continue;
            }
            for (int k = first; k < last; k += N) {
                const I lx = I::load(block_lanes.x + k), ly = I::load(block_lanes.y + k);
                const auto edge_term = [&](int e) {
                    if constexpr (BlockTerms) return I::load(terms.edge[e] + k);
                    else return I(t.edges[e].a) * lx + I(t.edges[e].b) * ly;
                };
                M covered(true);
                if constexpr (Small) {
                    covered = block_edges.covered();
                } else {
                    for (int e = 0; e < edges.count; ++e)
                        covered = covered & (I(edges.value[e]) + edge_term(edges.crossing[e]) >= I(0));
                }
                if (clipped) covered = covered & (I(px) + lx < I(work.size)) & (I(py) + ly < I(work.size));
                // No branch on coverage for a small plain triangle's lane
                // groups: whether one is covered is hard to predict there. A
                // large triangle's edge blocks have long runs of uncovered
                // groups, and a single lane is cheaper skipped.
                if ((Masked || BlockTerms || N == 1) && !any(covered)) continue;
                // A blend and a whole store rather than a masked one (slow
                // on AVX2 and SSE4): the tile's texels are this worker's.
                const F z = depth_at(k), stored = F::load(depth + k);
                M pass = covered & (z < stored);
                if constexpr (Masked) {
                    if (!any(pass)) continue;
                    pass = alpha_kept<N>(t, *surface, *work.mask, I(px) + lx, I(py) + ly, pass);
                }
                written += popcount_mask(bits(pass));
                select(pass, z, stored).store(depth + k);
            }
        }
    }
    return written;
}

template <int N, bool Masked>
std::uint64_t rasterize_depth_triangles(const DepthTileWork& work) {
    // As the color pass does (rasterize_tile_lanes): the triangle after
    // next requested now, its first two lines, all a plain caster reads
    // (edges, bounds, the depth and 1/w planes); a masked caster's
    // barycentric planes are in them too.
    constexpr std::size_t ahead = 2, bytes = 128;
    static_assert(offsetof(SetupTriangle, bary2_w) + sizeof(PlaneEquation) <= bytes);
    // A small plain triangle's edges step over its lane groups
    // (SmallEdges), as in the color pass, where the lanes allow.
    constexpr bool small = !Masked && small_edges<N, false>;
    std::uint64_t written = 0;
    const std::size_t count = work.triangles.size();
    for (std::size_t i = 0; i < count; ++i) {
        if (i + ahead < count) prefetch_setup(work.setup[work.triangles[i + ahead]], bytes);
        const std::uint32_t index = work.triangles[i];
        const SetupTriangle& t = work.setup[index];
        const SurfaceSetup* surface = Masked ? work.surface + index : nullptr;
        if (rasterize_large(t))
            written += work.perspective ? rasterize_depth_triangle<N, true, true, Masked>(work, t, surface)
                                        : rasterize_depth_triangle<N, false, true, Masked>(work, t, surface);
        else
            written += work.perspective ? rasterize_depth_triangle<N, true, false, Masked, small>(work, t, surface)
                                        : rasterize_depth_triangle<N, false, false, Masked, small>(work, t, surface);
    }
    return written;
}

template <int N>
std::uint64_t rasterize_depth_tile_lanes(const DepthTileWork& work) {
    return work.mask ? rasterize_depth_triangles<N, true>(work) : rasterize_depth_triangles<N, false>(work);
}
