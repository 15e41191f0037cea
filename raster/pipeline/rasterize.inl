// Stage 4b, z-buffered rasterization of one tile, written once over N-wide
// lanes. Included by each pipeline/isa/*.cpp inside its own namespace, after
// math/simd/<isa>.hpp, so every ISA gets its own copy of every function here
// (no inline function is shared, and so none can be merged across ISAs by
// the linker).
//
// Coverage is hierarchical: for each 8x8 block of the triangle's bounds, each
// edge function is evaluated exactly (int64) at the block's corners. A block
// outside one edge is skipped; an edge that holds for all four corners needs
// no per-pixel test, so a block inside all three (the common case for large
// triangles) takes a path with no edge tests at all. Only edges crossing the
// block are tested per pixel, in 32 bits: crossing bounds the value by
// 7 (|a| + |b|) < 2^28 at the corner, and by 2^29 anywhere in the block.
//
// Depth is clamped to [0, 1], tested LESS before shading (early z) and
// written with the color.

#include "pipeline/shade.inl"

// Which ISA this copy was compiled for. Inline, like every function here, so
// if this file were ever compiled outside an ISA namespace the linker would
// keep one copy for all backends and the dispatch test would see it.
inline Isa compiled_isa() {
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512DQ__) && defined(__AVX512VL__)
    return Isa::avx512;
#elif defined(__AVX2__) && defined(__FMA__)
    return Isa::avx2;
#elif defined(__SSE4_1__)
    return Isa::sse4;
#else
    return Isa::scalar;
#endif
}

// Integer min and max local to this ISA's namespace: std::min would be an
// inline template shared with every other translation unit.
inline int min_int(int a, int b) { return a < b ? a : b; }
inline int max_int(int a, int b) { return a < b ? b : a; }

struct EdgeAtBlock {
    std::int32_t value[3];  // E at the block's top-left pixel, for crossing edges
    int crossing[3];        // indices of the edges that cross the block
    int count;
};

// Classifies the block at pixel (px, py) against the triangle's edges;
// returns false when the block lies outside one of them.
inline bool classify_block(const SetupTriangle& t, int px, int py, EdgeAtBlock& out) {
    constexpr int last = block_size - 1;
    out.count = 0;
    for (int k = 0; k < 3; ++k) {
        const EdgeFunction& e = t.edges[k];
        const std::int64_t corner = e.c + std::int64_t(e.a) * px + std::int64_t(e.b) * py;
        const std::int64_t lo = corner + std::int64_t(min_int(e.a, 0)) * last + std::int64_t(min_int(e.b, 0)) * last;
        const std::int64_t hi = corner + std::int64_t(max_int(e.a, 0)) * last + std::int64_t(max_int(e.b, 0)) * last;
        if (hi < 0) return false;
        if (lo < 0) {
            out.value[out.count] = static_cast<std::int32_t>(corner);
            out.crossing[out.count++] = k;
        }
    }
    return true;
}

inline int popcount_mask(std::uint32_t m) { return __builtin_popcount(m); }

// One triangle's part of the tile. The draw's shading mode and sRGB flag
// are template arguments, so the lane loop carries no branch on them
// (gouraud_lowpoly at 1 thread: ~5% of the frame).
template <int N, Shading S, bool Srgb>
std::uint64_t rasterize_triangle(const TileWork& work, const SetupTriangle& t, const DrawRecord& draw) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    using M = simd::vbool<N>;
    static_assert(block_pixels % N == 0, "a block is a whole number of lane groups");

    std::uint64_t shaded = 0;
    const int x0 = max_int(t.min_x, work.x0), x1 = min_int(t.max_x + 1, work.x1);
    const int y0 = max_int(t.min_y, work.y0), y1 = min_int(t.max_y + 1, work.y1);
    for (int py = y0 & ~(block_size - 1); py < y1; py += block_size) {
        // Only the lane groups holding rows of the triangle's bounds can
        // be covered; small triangles skip the rest of the block.
        const int first = (max_int(y0 - py, 0) * block_size) / N * N;
        const int last = (min_int(y1 - py, block_size) * block_size + N - 1) / N * N;
        for (int px = x0 & ~(block_size - 1); px < x1; px += block_size) {
            EdgeAtBlock edges;
            if (!classify_block(t, px, py, edges)) continue;
            // Blocks reaching past the image's right or bottom edge mask
            // those pixels (the target is padded to whole blocks).
            const bool clipped = px + block_size > work.width || py + block_size > work.height;
            float* depth = work.target->depth_block_at(px, py);
            std::uint32_t* color = work.target->color_block_at(px, py);
            for (int k = first; k < last; k += N) {
                const I lx = I::load(block_lanes.x + k);
                const I ly = I::load(block_lanes.y + k);
                M covered(true);
                for (int e = 0; e < edges.count; ++e) {
                    const EdgeFunction& edge = t.edges[edges.crossing[e]];
                    covered = covered & (I(edges.value[e]) + I(edge.a) * lx + I(edge.b) * ly >= I(0));
                }
                if (clipped) covered = covered & (I(px) + lx < I(work.width)) & (I(py) + ly < I(work.height));
                if (!any(covered)) continue;
                const F fx = to_float(I(px) + lx) + F(t.offset_x);
                const F fy = to_float(I(py) + ly) + F(t.offset_y);
                // Clamped to [0, 1] (as D3D10 clamps to the viewport's
                // depth range): the plane, exact at the vertices, can round
                // a hair outside it between them (-5.9e-15 was seen).
                const F z = min(max(evaluate<N>(t.depth, fx, fy), F(0.0f)), F(1.0f));
                const M pass = covered & (z < F::load(depth + k));
                if (!any(pass)) continue;
                store_masked(depth + k, pass, z);
                store_masked(color + k, pass, shade_fragments<N, S, Srgb>(t, draw, fx, fy, pass));
                shaded += popcount_mask(bits(pass));
            }
        }
    }
    return shaded;
}

template <int N>
std::uint64_t rasterize_tile_lanes(const TileWork& work) {
    // Set-up triangles written by other threads come from memory
    // (setup_list.hpp): the lines of the triangle after next are requested
    // now, so small triangles do not wait for each in turn. Non-temporal:
    // each is read by this tile alone (or a neighbour), and a line left in
    // this core's cache would cost the front end an invalidation when it
    // rewrites the chunk (geometry_heavy at 2 threads: ~3%).
    constexpr std::size_t ahead = 2;
    std::uint64_t shaded = 0;
    const std::size_t count = work.triangles.size();
    for (std::size_t i = 0; i < count; ++i) {
        if (i + ahead < count) {
            const auto* next = reinterpret_cast<const char*>(work.setup + work.triangles[i + ahead]);
            for (std::size_t line = 0; line < sizeof(SetupTriangle); line += 64) __builtin_prefetch(next + line, 0, 0);
        }
        const SetupTriangle& t = work.setup[work.triangles[i]];
        const DrawRecord& draw = work.draws[t.draw];
        switch (draw.shading) {
            case Shading::flat:
                shaded += draw.srgb ? rasterize_triangle<N, Shading::flat, true>(work, t, draw)
                                    : rasterize_triangle<N, Shading::flat, false>(work, t, draw);
                break;
            case Shading::gouraud:
                shaded += draw.srgb ? rasterize_triangle<N, Shading::gouraud, true>(work, t, draw)
                                    : rasterize_triangle<N, Shading::gouraud, false>(work, t, draw);
                break;
            case Shading::phong:
                shaded += draw.srgb ? rasterize_triangle<N, Shading::phong, true>(work, t, draw)
                                    : rasterize_triangle<N, Shading::phong, false>(work, t, draw);
                break;
        }
    }
    return shaded;
}
