// Stages 1 and 1b over N lanes: vertex transform (vertex.hpp) and projection
// (project.hpp) of a lane-set of vertices at a time, bit for bit what
// transform_project_vertices computes one vertex at a time (the reference,
// project.cpp): the same float operations in the same order (glm's
// (m0 x + m1 y) + (m2 z + m3), never fused), IEEE division and square root,
// and the snap's double rounding done in float, where x * 256 is exact.
// Included by each SIMD backend's pipeline/isa/*.cpp inside its own
// namespace, like rasterize.inl.
//
// One part of the outcode is not a float comparison: a guard-band plane's
// sign is that of x + g w with g w exact (clip.cpp, in double). Lanes
// compare x against g w rounded, widened by a margin far above its rounding
// error; a lane inside the margin (a vertex on the guard band to 2^-20, or
// g w out of float's range) takes the reference outcode instead.

template <int N>
void transform_project_lanes(const MeshView& mesh, const VertexTransform& xf, const Viewport& viewport,
                             const GuardBand& guard, std::size_t first, std::size_t last, std::span<ClipVertex> out,
                             std::span<ProjectedVertex> projected) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    using B = simd::vbool<N>;
    const bool has_normals = !mesh.normals.empty();
    // The matrices' elements column by column, as glm stores them: its
    // operator[] is an inline function all the backends would share, one
    // ISA's copy serving the others (tests/check_isa_symbols.cmake).
    static_assert(sizeof(glm::mat4) == 16 * sizeof(float) && sizeof(glm::mat3) == 9 * sizeof(float));
    const float* vp = reinterpret_cast<const float*>(&xf.view_projection);
    const float* m = reinterpret_cast<const float*>(&xf.model);
    const float* nm = reinterpret_cast<const float*>(&xf.normal_matrix);
    const F width(static_cast<float>(viewport.width)), height(static_cast<float>(viewport.height));
    const F zero(0.0f), one(1.0f), half(0.5f), largest(std::numeric_limits<float>::max());
    const F limit(fixed::max_coordinate), subpixels(static_cast<float>(fixed::one));
    const F gx(guard.x), gy(guard.y), margin(0x1p-20f), floor_margin(0x1p-100f);
    alignas(64) float in[6][N];
    alignas(64) float clip[4][N], world[3][N], normal[3][N], window[2][N];
    alignas(64) std::int32_t snapped[2][N], codes[N];
    for (std::size_t base = first; base < last; base += N) {
        const std::size_t count = last - base < std::size_t(N) ? last - base : std::size_t(N);
        // A last, partial lane-set repeats its first vertex in the unused
        // lanes, which are computed and not stored.
        for (std::size_t k = 0; k < std::size_t(N); ++k) {
            const std::size_t i = base + (k < count ? k : 0);
            const glm::vec3& p = mesh.positions[i];
            const glm::vec3 n = has_normals ? mesh.normals[i] : glm::vec3(0.0f);
            in[0][k] = p.x;
            in[1][k] = p.y;
            in[2][k] = p.z;
            in[3][k] = n.x;
            in[4][k] = n.y;
            in[5][k] = n.z;
        }
        const F px = F::load(in[0]), py = F::load(in[1]), pz = F::load(in[2]);
        // Column j of a mat4 times (x, y, z, 1), row r.
        const auto row4 = [&](const float* a, int r) {
            return (F(a[r]) * px + F(a[4 + r]) * py) + (F(a[8 + r]) * pz + F(a[12 + r]));
        };
        const F cx = row4(vp, 0), cy = row4(vp, 1), cz = row4(vp, 2), cw = row4(vp, 3);
        cx.store(clip[0]);
        cy.store(clip[1]);
        cz.store(clip[2]);
        cw.store(clip[3]);
        for (int r = 0; r < 3; ++r) row4(m, r).store(world[r]);
        if (has_normals) {
            const F nx = F::load(in[3]), ny = F::load(in[4]), nz = F::load(in[5]);
            const auto row3 = [&](int r) { return F(nm[r]) * nx + F(nm[3 + r]) * ny + F(nm[6 + r]) * nz; };
            const F tx = row3(0), ty = row3(1), tz = row3(2);
            const F inv = one / sqrt(tx * tx + ty * ty + tz * tz);
            (tx * inv).store(normal[0]);
            (ty * inv).store(normal[1]);
            (tz * inv).store(normal[2]);
        }

        // Outcodes (clip.cpp): near z + w < 0, far w - z < 0, frustum sides.
        const auto bit = [&](B set, std::int32_t b) { return select(set, I(b), I(0)); };
        I code = bit(cz < -cw, 1 << 0) | bit(cw < cz, 1 << 1) | bit(cx < -cw, 1 << 6) | bit(cx > cw, 1 << 7) |
                 bit(cy < -cw, 1 << 8) | bit(cy > cw, 1 << 9);
        const B all = zero == zero;
        B uncertain = zero < zero;  // no lane yet
        const auto guard_bits = [&](F g, F v, std::int32_t below, std::int32_t above) {
            const F gw = g * cw;
            const F widen = abs(gw) * margin + floor_margin;
            const F lo = gw - widen, hi = gw + widen;  // lo < g w < hi, exactly
            const F neg = -v;
            code = code | bit(neg > hi, below) | bit(v > hi, above);
            // Neither side certain (NaN compares false both ways).
            uncertain = uncertain | andnot((neg > hi) | (neg < lo), all) | andnot((v > hi) | (v < lo), all);
        };
        guard_bits(gx, cx, 1 << 2, 1 << 3);
        guard_bits(gy, cy, 1 << 4, 1 << 5);

        // to_window (setup.cpp).
        const B finite = (abs(cx) <= largest) & (abs(cy) <= largest) & (abs(cz) <= largest) & (abs(cw) <= largest);
        const F inv_w = one / cw;
        const F x = (cx * inv_w + one) * half * width;
        const F y = (one - cy * inv_w) * half * height;
        const F z = cz * inv_w * half + half;
        const B placed = (cw > zero) & (cw <= largest) & (abs(x) < limit) & (abs(y) < limit) & (abs(z) <= largest);
        code = code | select(placed, I(0), I(std::int32_t(vertex_no_window)));
        code = select(finite, code, I(std::int32_t(vertex_not_finite)));
        code.store(codes);
        round_to_int(x * subpixels).store(snapped[0]);
        round_to_int(y * subpixels).store(snapped[1]);
        select(z < zero, zero, select(one < z, one, z)).store(window[0]);
        inv_w.store(window[1]);
        const std::uint32_t fallback = bits(uncertain & finite);

        for (std::size_t k = 0; k < count; ++k) {
            ClipVertex& v = out[base + k];
            v.clip = {clip[0][k], clip[1][k], clip[2][k], clip[3][k]};
            v.world = {world[0][k], world[1][k], world[2][k]};
            v.normal = has_normals ? glm::vec3(normal[0][k], normal[1][k], normal[2][k]) : glm::vec3(0.0f);
            v.color = glm::vec3(0.0f);
            ProjectedVertex& p = projected[base + k];
            p.code = std::uint32_t(codes[k]);
            if (fallback >> k & 1) p.code = outcode(v.clip, guard) | (p.code & vertex_no_window);
            p.window = {snapped[0][k], snapped[1][k], window[0][k], window[1][k]};
        }
    }
}
