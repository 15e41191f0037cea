// The extra outputs of N lanes of one triangle's fragments (output_planes.hpp):
// the draw's object id, the triangle's id and the unit shading normal, into
// the planes' block at `block`, lanes [k, k + N). Included by rasterize.inl
// inside an ISA's namespace, after shade.inl.
//
// The normal is interpolated with separate multiplies and adds, an exact
// division and sqrt (not madd, rcp or rsqrt, which differ between ISAs:
// math/simd/lanes.hpp), so every ISA writes the same bits.
template <int N, Shading S>
void store_outputs(const OutputPlanes& planes, const OutputSetup& setup, std::uint32_t object_id,
                   [[maybe_unused]] const PerspectivePlanes<N>& perspective, std::size_t block, int k,
                   simd::vbool<N> mask) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    const std::size_t at = block * block_pixels + std::size_t(k);
    if (planes.object_id) store_masked(planes.object_id + at, mask, I(static_cast<std::int32_t>(object_id)));
    if (planes.triangle_id) store_masked(planes.triangle_id + at, mask, I(static_cast<std::int32_t>(setup.triangle)));
    if (!planes.normal) return;
    const float* n = setup.normal;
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
    float* out = planes.normal + 3 * block * block_pixels + std::size_t(k);
    store_masked(out, mask, normal.x);
    store_masked(out + block_pixels, mask, normal.y);
    store_masked(out + 2 * block_pixels, mask, normal.z);
}
