// The extra outputs of N lanes of one triangle's fragments (output_planes.hpp):
// the draw's object id, the triangle's id and the unit shading normal, for
// lanes [k, k + N) of the block at (px, py), into the row-major buffers.
// Included by rasterize.inl inside an ISA's namespace, after shade.inl.
//
// The normal is interpolated with separate multiplies and adds, an exact
// division and sqrt (not madd, rcp or rsqrt, which differ between ISAs:
// math/simd/lanes.hpp), so every ISA writes the same bits.

// Stores the lanes of `mask` into a row-major buffer. A lane group is part
// of one block row, or at width 16 two whole rows: the second row's store is
// based 8 elements before it, so that its lanes 8 to 15 land on it. A block
// reaching past the image (`clipped`) stores lane by lane: a masked store
// may read and write back the lanes it leaves (sse4.hpp), which past the
// row's end are another tile's pixels.
template <int N, class T, class V>
void store_rows(T* plane, int width, int px, int py, int k, bool clipped, simd::vbool<N> mask, V value) {
    T* row = plane + std::size_t(py + k / block_size) * std::size_t(width) + std::size_t(px);
    if (clipped) {
        alignas(64) std::int32_t lanes[N];
        value.store(lanes);
        for (std::uint32_t m = bits(mask); m != 0; m &= m - 1) {
            const int lane = __builtin_ctz(m), at = k % block_size + lane;
            row[std::size_t(at / block_size) * std::size_t(width) + std::size_t(at % block_size)] = T(lanes[lane]);
        }
        return;
    }
    if constexpr (N <= block_size) {
        store_masked(row + k % block_size, mask, value);
    } else {
        static_assert(N == 2 * block_size);
        const simd::vbool<N> first = simd::vint<N>::load(block_lanes.y + k) < simd::vint<N>(k / block_size + 1);
        store_masked(row, first & mask, value);
        store_masked(row + std::size_t(width) - block_size, andnot(first, mask), value);
    }
}

template <int N, Shading S>
void store_outputs(const OutputPlanes& planes, const OutputSetup* setup, std::uint32_t object_id,
                   [[maybe_unused]] const PerspectivePlanes<N>& perspective, int px, int py, int k, bool clipped,
                   simd::vbool<N> mask) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    const int width = planes.width;
    if (planes.object_id)
        store_rows<N>(planes.object_id, width, px, py, k, clipped, mask, I(static_cast<std::int32_t>(object_id)));
    if (planes.triangle_id)
        store_rows<N>(planes.triangle_id, width, px, py, k, clipped, mask,
                      I(static_cast<std::int32_t>(setup->triangle)));
    if (!planes.normal) return;
    const float* n = setup->normal;
    V3<F> normal{F(n[0]), F(n[1]), F(n[2])};
    if constexpr (S != Shading::flat) {
        const F w = F(1.0f) / perspective.inv_w;
        const F b1 = perspective.bary1_w * w, b2 = perspective.bary2_w * w;
        const auto lerp = [&](int c) { return (F(n[c]) + b1 * F(n[3 + c])) + b2 * F(n[6 + c]); };
        normal = {lerp(0), lerp(1), lerp(2)};
        const F length = sqrt((normal.x * normal.x + normal.y * normal.y) + normal.z * normal.z);
        const F inverse = select(length > F(0.0f), F(1.0f) / length, F(0.0f));
        normal = {normal.x * inverse, normal.y * inverse, normal.z * inverse};
    }
    // Interleaved x, y, z: lane by lane.
    alignas(64) float channel[3][N];
    normal.x.store(channel[0]);
    normal.y.store(channel[1]);
    normal.z.store(channel[2]);
    for (std::uint32_t m = bits(mask); m != 0; m &= m - 1) {
        const int lane = __builtin_ctz(m), at = k + lane;
        float* out = planes.normal +
                     3 * (std::size_t(py + at / block_size) * std::size_t(width) + std::size_t(px + at % block_size));
        for (int c = 0; c < 3; ++c) out[c] = channel[c][lane];
    }
}
