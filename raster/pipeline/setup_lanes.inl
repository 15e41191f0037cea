// Stage 3 over N lanes (setup_lanes.hpp): a group of input triangles culled
// and set up N at a time, bit for bit what assemble.cpp's reference path
// (place_triangle, finish_setup) computes one at a time. Included by each
// SIMD backend's pipeline/isa/*.cpp inside its own namespace, like
// rasterize.inl.
//
// Where the reference is 64-bit, lanes are exact in 32 bits for a triangle
// whose extent along x and y is below 2^15 sub-pixels (its edge
// coefficients a, b then too), with coordinates below 2^23 (to_window):
// - the doubled area, a difference of two products below 2^30;
// - an edge's constant floor((E00 - bias) / 256), E00 = a (128 - x) +
//   b (128 - y): with x = 256 X + f (0 <= f < 256), it is
//   floor(L / 256) - (a X + b Y) for L = a (128 - fx) + b (128 - fy) - bias,
//   |L| < 2^23 and |a X + b Y| < 2^31, and the dropped low bits are L's;
// - 1 / area: float(65536 / double(n)) equals 65536.0f / float(n) for an
//   integer 0 < n < 2^24, as a float midpoint m != q = 65536 / n lies at
//   least 2^-25 q / n > 2^-49 q from q, beyond double's rounding of q.
// The other float operations are the reference's, in its order, unfused.

template <int N>
void setup_group_lanes(const LaneDraw& d, const std::uint32_t* indices, int count, SetupGroup& out, SetupTriangle* to) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    using B = simd::vbool<N>;
    static_assert(SetupGroup::size % N == 0, "a group is a whole number of lane-sets");
    static_assert(sizeof(ProjectedVertex) == 5 * sizeof(std::int32_t) && sizeof(ClipVertex) % sizeof(float) == 0);
    static_assert(vertex_no_window == 1u << 31, "the sign bit: a lane tests it by v < 0");
    constexpr int projected_words = 5, vertex_words = sizeof(ClipVertex) / sizeof(float);
    const auto* index_words = reinterpret_cast<const std::int32_t*>(indices);
    const auto* projected = reinterpret_cast<const std::int32_t*>(d.projected.data());
    const auto* vertices = reinterpret_cast<const std::int32_t*>(d.vertices.data());
    // In locals: the record stores below could alias `d` for the compiler.
    const Shading shading = d.shading;
    const bool flat = shading == Shading::flat;
    const std::uint32_t draw = d.draw;
    const ClipVertex* const clip_vertices = d.vertices.data();
    const B all(true);
    const auto nonzero = [](I v) { return (v < I(0)) | (v >= I(1)); };
    const auto is_zero = [&](I v) { return andnot(nonzero(v), all); };
    const auto lesser = [](I a, I b) { return select(a < b, a, b); };
    const auto greater = [](I a, I b) { return select(a < b, b, a); };
    const I near_edge(fixed::half + d.viewport.sample_reach), far_edge(fixed::half - d.viewport.sample_reach);
    const I last_x(d.viewport.width - 1), last_y(d.viewport.height - 1);
    const F scale(1.0f / float(fixed::one)), area_scale(float(fixed::one) * float(fixed::one));

    // The lanes' results, structure of arrays, for the per-triangle stores.
    alignas(64) std::int32_t edge_a[3][N], edge_b[3][N], edge_c[3][N], fraction[3][N], bounds[4][N];
    alignas(64) float offset[2][N], planes[4][3][N], point[6][N];
    out.set_up = out.rejected = out.front = 0;
    int written = 0;  // to[written] is the next set-up triangle's
    for (int base = 0; base < count; base += N) {
        const I lane = I::load(block_lanes.index) + I(base);
        const B live = lane < I(count);
        // Lanes past the count repeat triangle 0, computed and not stored.
        const I first = select(live, lane, I(0)) * I(3);
        const I i0 = gather(index_words, first), i1 = gather(index_words, first + I(1)),
                i2 = gather(index_words, first + I(2));
        const auto window = [&](I v, int word) { return gather(projected, v * I(projected_words) + I(word)); };
        const auto vertex = [&](I v, int word) { return as_float(gather(vertices, v * I(vertex_words) + I(word))); };

        // assemble_triangles' order: a vertex not finite, then all outside
        // one plane, reject; a plane cuts it: the reference clips; then a
        // vertex with no window position rejects (emit_unclipped).
        const I c0 = window(i0, 4), c1 = window(i1, 4), c2 = window(i2, 4);
        const I any_code = c0 | c1 | c2;
        const B early = ((any_code & I(std::int32_t(vertex_not_finite))) >= I(1)) | nonzero(c0 & c1 & c2);
        const B clipped = andnot(early, (any_code & I(std::int32_t(outcode_clip_bits))) >= I(1));
        B rejected = early | andnot(clipped, any_code < I(0));
        const B candidate = andnot(rejected | clipped, live);
        rejected = rejected & live;

        const I ax = window(i0, 0), ay = window(i0, 1), bx = window(i1, 0), by = window(i1, 1);
        const I cx = window(i2, 0), cy = window(i2, 1);
        const I x_min = lesser(lesser(ax, bx), cx), x_max = greater(greater(ax, bx), cx);
        const I y_min = lesser(lesser(ay, by), cy), y_max = greater(greater(ay, by), cy);
        const B in_range = ((x_max - x_min) < I(1 << 15)) & ((y_max - y_min) < I(1 << 15));
        const I area = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
        const B front = area < I(0);
        const I size = select(front, I(0) - area, area);

        // place_triangle's bounds: exact at any extent.
        const I x0 = greater(I(0), (x_min - near_edge + I(fixed::one - 1)) >> fixed::subpixel_bits);
        const I y0 = greater(I(0), (y_min - near_edge + I(fixed::one - 1)) >> fixed::subpixel_bits);
        const I x1 = lesser(last_x, (x_max - far_edge) >> fixed::subpixel_bits);
        const I y1 = lesser(last_y, (y_max - far_edge) >> fixed::subpixel_bits);
        const B empty = (x1 < x0) | (y1 < y0);
        const B culled = in_range & culled_by_facing(area, d.cull);
        rejected = rejected | (candidate & (empty | culled));
        const B placed = andnot(empty | culled, candidate & in_range & (size < I(1 << 24)));
        out.rejected |= bits(rejected) << base;
        out.set_up |= bits(placed) << base;
        out.front |= bits(placed & front) << base;
        if (!any(placed)) continue;
        x0.store(bounds[0]);
        y0.store(bounds[1]);
        x1.store(bounds[2]);
        y1.store(bounds[3]);

        // finish_setup: front-facing triangles are wound (a, c, b).
        const I s1 = select(front, i2, i1), s2 = select(front, i1, i2);
        const I v1x = select(front, cx, bx), v1y = select(front, cy, by);
        const I v2x = select(front, bx, cx), v2y = select(front, by, cy);
        const auto edge = [&](int k, I xi, I yi, I xj, I yj) {
            const I a = yi - yj, b = xj - xi;
            const B top_left = (a >= I(1)) | (is_zero(a) & (b >= I(1)));
            const I fx = xi & I(fixed::one - 1), fy = yi & I(fixed::one - 1);
            const I low = a * (I(fixed::half) - fx) + b * (I(fixed::half) - fy) - select(top_left, I(0), I(1));
            a.store(edge_a[k]);
            b.store(edge_b[k]);
            ((low >> fixed::subpixel_bits) - (a * (xi >> fixed::subpixel_bits) + b * (yi >> fixed::subpixel_bits)))
                .store(edge_c[k]);
            (low & I(fixed::one - 1)).store(fraction[k]);
        };
        edge(0, ax, ay, v1x, v1y);
        edge(1, v1x, v1y, v2x, v2y);
        edge(2, v2x, v2y, ax, ay);

        const F x0f = to_float(ax) * scale, y0f = to_float(ay) * scale;
        const F dx1 = to_float(v1x - ax) * scale, dy1 = to_float(v1y - ay) * scale;
        const F dx2 = to_float(v2x - ax) * scale, dy2 = to_float(v2y - ay) * scale;
        const F inv_det = area_scale / to_float(size);
        (F(0.5f) - x0f).store(offset[0]);
        (F(0.5f) - y0f).store(offset[1]);
        const auto plane = [&](int p, F u0, F u1, F u2) {
            const F du1 = u1 - u0, du2 = u2 - u0;
            u0.store(planes[p][0]);
            ((du1 * dy2 - du2 * dy1) * inv_det).store(planes[p][1]);
            ((du2 * dx1 - du1 * dx2) * inv_det).store(planes[p][2]);
        };
        const auto window_float = [&](I v, int word) { return as_float(window(v, word)); };
        const F w0 = window_float(i0, 3), w1 = window_float(s1, 3), w2 = window_float(s2, 3);
        plane(0, window_float(i0, 2), window_float(s1, 2), window_float(s2, 2));
        plane(1, w0, w1, w2);
        plane(2, F(0.0f), w1, F(0.0f));
        plane(3, F(0.0f), F(0.0f), w2);

        constexpr int world_word = offsetof(ClipVertex, world) / 4;
        if (flat) {
            // flat_point: the centroid and glm::normalize(glm::cross(b - a, c - a)).
            F p[3][3];
            for (int k = 0; k < 3; ++k) {
                const I v = k == 0 ? i0 : k == 1 ? i1 : i2;
                for (int c = 0; c < 3; ++c) p[k][c] = vertex(v, world_word + c);
            }
            for (int c = 0; c < 3; ++c) ((p[0][c] + p[1][c] + p[2][c]) / F(3.0f)).store(point[c]);
            F e1[3], e2[3];
            for (int c = 0; c < 3; ++c) {
                e1[c] = p[1][c] - p[0][c];
                e2[c] = p[2][c] - p[0][c];
            }
            const F nx = e1[1] * e2[2] - e2[1] * e1[2], ny = e1[2] * e2[0] - e2[2] * e1[0],
                    nz = e1[0] * e2[1] - e2[0] * e1[1];
            const F inverse = F(1.0f) / sqrt(nx * nx + ny * ny + nz * nz);
            (nx * inverse).store(point[3]);
            (ny * inverse).store(point[4]);
            (nz * inverse).store(point[5]);
        }

        // Each set-up triangle in its record, as finish_setup stores it;
        // the attributes a triangle at a time (gathering them for all
        // lanes cost more than the subtractions they feed).
        alignas(64) std::int32_t corner[3][N];
        i0.store(corner[0]);
        s1.store(corner[1]);
        s2.store(corner[2]);
        // a0, a1 - a0, a2 - a0 of one field in `slots`: the field a constant,
        // so each is a load at a fixed offset.
        const auto differences = [](float* slots, glm::vec3 ClipVertex::*field, const ClipVertex& a0,
                                    const ClipVertex& a1, const ClipVertex& a2) {
            for (int c = 0; c < 3; ++c) {
                slots[c] = (a0.*field)[c];
                slots[c + 3] = (a1.*field)[c] - (a0.*field)[c];
                slots[c + 6] = (a2.*field)[c] - (a0.*field)[c];
            }
        };
        for (std::uint32_t set = bits(placed); set != 0; set &= set - 1) {
            const int l = __builtin_ctz(set);
            SetupTriangle& t = to[written++];
            for (int k = 0; k < 3; ++k) {
                t.edges[k] = {edge_a[k][l], edge_b[k][l], edge_c[k][l]};
                t.edge_fraction[k] = std::uint8_t(fraction[k][l]);
            }
            t.small_extent = true;  // in_range
            t.min_x = std::int16_t(bounds[0][l]);
            t.min_y = std::int16_t(bounds[1][l]);
            t.max_x = std::int16_t(bounds[2][l]);
            t.max_y = std::int16_t(bounds[3][l]);
            t.offset_x = offset[0][l];
            t.offset_y = offset[1][l];
            const auto plane_at = [&](int p) {
                return PlaneEquation{planes[p][0][l], planes[p][1][l], planes[p][2][l]};
            };
            t.depth = plane_at(0);
            t.inv_w = plane_at(1);
            t.bary1_w = plane_at(2);
            t.bary2_w = plane_at(3);
            t.draw = draw;
            const ClipVertex& a0 = clip_vertices[corner[0][l]];
            const ClipVertex& a1 = clip_vertices[corner[1][l]];
            const ClipVertex& a2 = clip_vertices[corner[2][l]];
            if (shading == Shading::gouraud) {
                differences(t.attributes, gouraud_attributes[0], a0, a1, a2);
            } else if (shading == Shading::phong) {
                differences(t.attributes, phong_attributes[0], a0, a1, a2);
                differences(t.attributes + 9, phong_attributes[1], a0, a1, a2);
            }
            if (flat) {
                out.world[base + l] = {point[0][l], point[1][l], point[2][l]};
                out.normal[base + l] = {point[3][l], point[4][l], point[5][l]};
            }
        }
    }
}
