// Stage 1b, Gouraud vertex lighting over N lanes: each vertex's color is the
// lighting equation (lighting.hpp) at its world position and normal,
// clamped to [0, 1], as light_point computes it one vertex at a time (the
// reference, lighting.cpp). Included by each SIMD backend's pipeline/isa/*.cpp
// inside its own namespace, like rasterize.inl.
//
// Vertices are ClipVertex records (52 bytes, vertex.hpp), so each lane-set
// is gathered into a small structure of arrays and its colors scattered
// back: ~10 copies per vertex against the ~100 operations of two lights.

template <int N>
void light_vertices_lanes(const ShadeParams& shade, std::span<const ShadeLight> lights, std::span<ClipVertex> vertices,
                          std::span<glm::vec3> specular) {
    using F = simd::vfloat<N>;
    const V3<F> eye = splat<F>(shade.eye);
    alignas(64) float in[6][N];
    alignas(64) float out[6][N];
    for (std::size_t first = 0; first < vertices.size(); first += N) {
        const std::size_t count = vertices.size() - first < std::size_t(N) ? vertices.size() - first : std::size_t(N);
        // A last, partial lane-set repeats its first vertex in the unused
        // lanes, so they compute something finite and are not stored.
        for (std::size_t k = 0; k < std::size_t(N); ++k) {
            const ClipVertex& v = vertices[first + (k < count ? k : 0)];
            for (int c = 0; c < 3; ++c) {
                in[c][k] = v.world[c];
                in[3 + c][k] = v.normal[c];
            }
        }
        const V3<F> p{F::load(in[0]), F::load(in[1]), F::load(in[2])};
        const V3<F> n{F::load(in[3]), F::load(in[4]), F::load(in[5])};
        if (specular.empty()) {
            const V3<F> c = evaluate_lighting<N>(shade, lights, p, n, normalize(eye - p));
            saturate(c.x).store(out[0]);
            saturate(c.y).store(out[1]);
            saturate(c.z).store(out[2]);
            for (std::size_t k = 0; k < count; ++k) vertices[first + k].color = {out[0][k], out[1][k], out[2][k]};
            continue;
        }
        V3<F> s;
        const V3<F> c = evaluate_lighting<N, true>(shade, lights, p, n, normalize(eye - p), simd::vbool<N>(true), &s);
        const F parts[6] = {c.x, c.y, c.z, s.x, s.y, s.z};
        for (int k = 0; k < 6; ++k) saturate(parts[k]).store(out[k]);
        for (std::size_t k = 0; k < count; ++k) {
            vertices[first + k].color = {out[0][k], out[1][k], out[2][k]};
            specular[first + k] = {out[3][k], out[4][k], out[5][k]};
        }
    }
}
