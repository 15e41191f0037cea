// The reach bound's box over N lanes (reach.hpp): N input triangles at a
// time, their corners gathered, the box kept per lane and reduced at the
// end, so that no triangle costs a branch. Included by each backend's
// pipeline/isa/*.cpp inside its own namespace, like setup_lanes.inl.

template <int N>
ReachBox reach_box_lanes(const ProjectedVertex* projected_vertices, const std::uint32_t* indices, int count,
                         Cull cull) {
    using I = simd::vint<N>;
    using B = simd::vbool<N>;
    static_assert(sizeof(ProjectedVertex) == 5 * sizeof(std::int32_t));
    static_assert(vertex_no_window == 1u << 31, "the sign bit: a lane tests it by v < 0");
    constexpr int projected_words = 5;
    static_assert(max_draw_vertices * projected_words <= 0x7fffffff, "word offsets of corners fit a lane");
    const auto* index_words = reinterpret_cast<const std::int32_t*>(indices);
    const auto* projected = reinterpret_cast<const std::int32_t*>(projected_vertices);
    const auto nonzero = [](I v) { return (v < I(0)) | (v >= I(1)); };
    const auto lesser = [](I a, I b) { return select(a < b, a, b); };
    const auto greater = [](I a, I b) { return select(a < b, b, a); };
    const I wide(std::int32_t(outcode_clip_bits | vertex_not_finite | vertex_no_window));
    const I planes(std::int32_t(~(vertex_not_finite | vertex_no_window)));
    I x0(std::numeric_limits<std::int32_t>::max()), y0 = x0, x1(std::numeric_limits<std::int32_t>::min()), y1 = x1;
    B kept_any(false);
    for (int base = 0; base < count; base += N) {
        const I lane = I::load(block_lanes.index) + I(base);
        const B live = lane < I(count);
        // Lanes past the count repeat triangle 0, which is not kept.
        const I first = select(live, lane, I(0)) * I(3);
        const I i0 = gather(index_words, first) * I(projected_words);
        const I i1 = gather(index_words, first + I(1)) * I(projected_words);
        const I i2 = gather(index_words, first + I(2)) * I(projected_words);
        const I c0 = gather(projected, i0 + I(4)), c1 = gather(projected, i1 + I(4)), c2 = gather(projected, i2 + I(4));
        // All outside one plane: setup rejects it. Else one a plane cuts, or
        // with a corner without a window position, may reach anything.
        const B candidate = andnot(nonzero(c0 & c1 & c2 & planes), live);
        if (any(candidate & nonzero((c0 | c1 | c2) & wide))) return reach_whole;
        const I ax = gather(projected, i0), ay = gather(projected, i0 + I(1));
        const I bx = gather(projected, i1), by = gather(projected, i1 + I(1));
        const I cx = gather(projected, i2), cy = gather(projected, i2 + I(1));
        const I x_min = lesser(lesser(ax, bx), cx), x_max = greater(greater(ax, bx), cx);
        const I y_min = lesser(lesser(ay, by), cy), y_max = greater(greater(ay, by), cy);
        // setup_lanes.inl's range where the doubled area is exact in 32 bits.
        const B in_range = ((x_max - x_min) < I(1 << 15)) & ((y_max - y_min) < I(1 << 15));
        const I area = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
        const B kept = andnot(in_range & culled_by_facing(area, cull), candidate);
        x0 = select(kept, lesser(x0, x_min), x0);
        y0 = select(kept, lesser(y0, y_min), y0);
        x1 = select(kept, greater(x1, x_max), x1);
        y1 = select(kept, greater(y1, y_max), y1);
        kept_any = kept_any | kept;
    }
    ReachBox box{1, 1, 0, 0};
    if (!any(kept_any)) return box;
    alignas(64) std::int32_t lanes[4][N];
    x0.store(lanes[0]);
    y0.store(lanes[1]);
    x1.store(lanes[2]);
    y1.store(lanes[3]);
    box = {lanes[0][0], lanes[1][0], lanes[2][0], lanes[3][0]};
    for (int l = 1; l < N; ++l) {
        box.x0 = std::min(box.x0, lanes[0][l]);
        box.y0 = std::min(box.y0, lanes[1][l]);
        box.x1 = std::max(box.x1, lanes[2][l]);
        box.y1 = std::max(box.y1, lanes[3][l]);
    }
    return box;
}
