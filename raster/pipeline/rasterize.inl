// Stage 4b, z-buffered rasterization of one tile, written once over N-wide
// lanes. Included by each pipeline/isa/*.cpp inside its own namespace, after
// math/simd/<isa>.hpp, so every ISA gets its own copy of every function here
// (no inline function is shared, and so none can be merged across ISAs by
// the linker).
//
// Coverage is hierarchical: for each 8x8 block of the triangle's bounds, each
// edge function is known exactly (int64) at the block's corners. A block
// outside one edge is skipped; an edge that holds for all four corners needs
// no per-pixel test, so a block inside all three (the common case for large
// triangles) takes a path with no edge tests at all. Only edges crossing the
// block are tested per pixel, in 32 bits: crossing bounds the value by
// 7 (|a| + |b|) < 2^28 at the corner, and by 2^29 anywhere in the block.
//
// A large triangle's edges and planes are evaluated at a pixel as their
// value at its block's first pixel plus a term that depends only on the
// pixel's place in the block (LaneTerms), so the terms serve every block of
// the triangle: one add per lane group instead of two multiplies and two
// adds. A small triangle's are evaluated at the pixel (rasterize_large below
// says where the line is and why).
//
// Depth is clamped to [0, 1], tested LESS before shading (early z) and
// written with the color.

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

#include "pipeline/sample.inl"
#include "pipeline/shade.inl"
#include "pipeline/store_outputs.inl"

struct EdgeAtBlock {
    std::int32_t value[3];  // E at the block's top-left pixel, for crossing edges
    int crossing[3];        // indices of the edges that cross the block
    int count;
};

// The triangle's edges at block granularity: E is affine, so from a block's
// top-left pixel its least and greatest values over the block's pixels are
// fixed offsets (7 min(a, 0) + 7 min(b, 0) and 7 max(a, 0) + 7 max(b, 0)),
// and the next block of the row is 8 a on.
struct BlockEdges {
    std::int64_t at[3] = {};         // E at the current block's top-left pixel
    std::int64_t least[3], most[3];  // offsets from `at` to E's extremes over the block
    std::int64_t step[3];            // 8 a

    explicit BlockEdges(const SetupTriangle& t) {
        // |a|, |b| < 2^24 (the guard band keeps window coordinates within
        // 2^15 pixels, 2^23 in fixed point), so the sums fit in 32 bits.
        constexpr int last = block_size - 1;
        for (int k = 0; k < 3; ++k) {
            const EdgeFunction& e = t.edges[k];
            least[k] = std::int64_t(min_int(e.a, 0) + min_int(e.b, 0)) * last;
            most[k] = std::int64_t(max_int(e.a, 0) + max_int(e.b, 0)) * last;
            step[k] = std::int64_t(e.a) * block_size;
        }
    }
    void place(const SetupTriangle& t, int px, int py) {
        for (int k = 0; k < 3; ++k) {
            const EdgeFunction& e = t.edges[k];
            at[k] = e.c + std::int64_t(e.a) * px + std::int64_t(e.b) * py;
        }
    }
    void next_block() {
        for (int k = 0; k < 3; ++k) at[k] += step[k];
    }
    // Classifies the current block; false when it lies outside an edge.
    bool classify(EdgeAtBlock& out) const {
        out.count = 0;
        for (int k = 0; k < 3; ++k) {
            if (at[k] + most[k] < 0) return false;
            if (at[k] + least[k] < 0) {
                out.value[out.count] = static_cast<std::int32_t>(at[k]);
                out.crossing[out.count++] = k;
            }
        }
        return true;
    }
};

inline int popcount_mask(std::uint32_t m) { return __builtin_popcount(m); }

#include "pipeline/shade_queue.inl"

// The planes a shading mode reads, in this order: depth, then (not flat
// unless a surface draw) 1/w and the barycentrics over w that shade.inl
// divides by it.
template <Shading S, bool Surface>
inline constexpr int plane_count = S == Shading::flat && !Surface ? 1 : 4;
inline constexpr PlaneEquation SetupTriangle::*plane_equations[] = {&SetupTriangle::depth, &SetupTriangle::inv_w,
                                                                    &SetupTriangle::bary1_w, &SetupTriangle::bary2_w};

// A plane at pixel centres (fx, fy) relative to vertex 0 (setup.hpp).
template <int N>
simd::vfloat<N> evaluate(const PlaneEquation& p, simd::vfloat<N> fx, simd::vfloat<N> fy) {
    using F = simd::vfloat<N>;
    return (F(p.at_v0) + F(p.dx) * fx) + F(p.dy) * fy;
}

// One triangle's edge and plane terms for each pixel of a block, relative
// to the block's first pixel: a x + b y (exact in int32) and dx x + dy y, x
// and y in 0..7. Filled for the whole block at once: only large triangles
// use them, and those reach every lane group. The float terms are the same
// operations at every width, so depth stays bit-identical across ISAs
// (setup.hpp).
//
// It also copies the planes' coefficients, structure of arrays, for the
// value at each block's corner: kept in the triangle, where the tile's
// depth and color stores might (as far as the compiler knows) write, they
// were loaded again for every block.
template <int N, int Planes>
struct LaneTerms {
    alignas(64) std::int32_t edge[3][block_pixels];
    alignas(64) float plane[Planes][block_pixels];
    float at_v0[Planes], dx[Planes], dy[Planes];
    float offset_x, offset_y;

    explicit LaneTerms(const SetupTriangle& t) : offset_x(t.offset_x), offset_y(t.offset_y) {
        using I = simd::vint<N>;
        using F = simd::vfloat<N>;
        for (int i = 0; i < Planes; ++i) {
            const PlaneEquation& p = t.*plane_equations[i];
            at_v0[i] = p.at_v0;
            dx[i] = p.dx;
            dy[i] = p.dy;
        }
        for (int k = 0; k < block_pixels; k += N) {
            const I lx = I::load(block_lanes.x + k), ly = I::load(block_lanes.y + k);
            for (int e = 0; e < 3; ++e) (I(t.edges[e].a) * lx + I(t.edges[e].b) * ly).store(edge[e] + k);
            const F fx = to_float(lx), fy = to_float(ly);
            for (int i = 0; i < Planes; ++i) (F(dx[i]) * fx + F(dy[i]) * fy).store(plane[i] + k);
        }
    }
    // The planes at the centre of the first pixel of the block at (px, py).
    void at_block(int px, int py, float (&out)[Planes]) const {
        const float bx = float(px) + offset_x, by = float(py) + offset_y;
        for (int i = 0; i < Planes; ++i) out[i] = (at_v0[i] + dx[i] * bx) + dy[i] * by;
    }
};

// Small triangles evaluate at the pixel and have no terms.
struct NoLaneTerms {
    explicit NoLaneTerms(const SetupTriangle&) {}
};

// Whether every value triangle t's edges take at the pixels of the blocks
// holding [x0, x1) x [y0, y1) (within the tile, 64 x 64 pixels) fits
// int32: E is affine, so it is within |E| at the blocks' first pixel (here
// below 2^30) plus 63 (|a| + |b|) (here below 63 2^23 < 2^30). A
// mesh's small triangle always fits (its edges are a few thousand at
// most), and setup marks those it knows fit (small_extent, setup.hpp);
// one mostly outside the image, whose bounds the image clips, may not.
inline bool edges_fit_int32(const SetupTriangle& t, int x0, int y0) {
    if (t.small_extent) return true;
    const int bx = x0 & ~(block_size - 1), by = y0 & ~(block_size - 1);
    bool fit = true;
    for (int k = 0; k < 3; ++k) {
        const EdgeFunction& e = t.edges[k];
        const std::int64_t at = e.c + std::int64_t(e.a) * bx + std::int64_t(e.b) * by;
        const std::uint32_t reach = std::uint32_t(e.a + (1 << 22)) | std::uint32_t(e.b + (1 << 22));
        fit = fit & (std::uint64_t(at + (std::int64_t(1) << 30)) < (std::uint64_t(1) << 31)) & (reach < (1u << 23));
    }
    return fit;
}

// A small triangle's three edges over the lane groups of its blocks, when
// they fit int32 there (edges_fit_int32) and a lane group is whole block
// rows (N >= 8): then no block needs classifying, since a pixel is covered
// where the three values ORed have no sign bit, and the values step by b
// from one lane group to the next. Exact: the same integers as at the pixel.
template <int N>
struct SmallEdges {
    simd::vint<N> lanes[3];  // a x + b y of the lanes of a block's first group
    simd::vint<N> step[3];   // to the next group, N / 8 rows down: b N / 8
    simd::vint<N> at[3];     // at the current group's lanes

    explicit SmallEdges(const SetupTriangle& t) {
        using I = simd::vint<N>;
        static_assert(N % block_size == 0, "a lane group is whole block rows");
        const I lx = I::load(block_lanes.x), ly = I::load(block_lanes.y);
        for (int e = 0; e < 3; ++e) {
            lanes[e] = I(t.edges[e].a) * lx + I(t.edges[e].b) * ly;
            step[e] = I(t.edges[e].b * (N / block_size));
        }
    }
    // The first lane group of row `row` of the block at (px, py).
    void place(const SetupTriangle& t, int px, int py, int row) {
        for (int e = 0; e < 3; ++e) {
            const EdgeFunction& f = t.edges[e];
            at[e] =
                simd::vint<N>(std::int32_t(f.c + std::int64_t(f.a) * px + std::int64_t(f.b) * (py + row))) + lanes[e];
        }
    }
    // The current group's covered lanes; moves on to the next group.
    simd::vbool<N> covered() {
        const simd::vbool<N> inside = simd::vint<N>(-1) < (at[0] | at[1] | at[2]);
        next_group();
        return inside;
    }
    void next_group() {
        for (int e = 0; e < 3; ++e) at[e] = at[e] + step[e];
    }
};

// The kernel's way through a small triangle's blocks: SmallEdges where the
// lanes allow and a blend draw's blocks are not composed on reaching them
// (SmallEdges does not classify the blocks it visits), else BlockEdges.
template <int N, bool Blend>
inline constexpr bool small_edges = N % block_size == 0 && !Blend;

// One triangle's part of the tile. The draw's shading mode, sRGB flag and
// whether it is a surface draw (`surface` its triangle's attributes) are
// template arguments, so the lane loop carries no branch on them; so is
// whether edges and planes are evaluated from block terms (BlockTerms) or
// at the pixel, and whether the frame's extra outputs take the draw
// (Outputs, `output` the triangle's OutputSetup): a frame without them runs
// the same code as before they existed. A surface draw's depth is written
// after shading, which may discard fragments (alpha test); a blend draw's
// (Blend, a surface draw, never in the outputs) never, and its color goes
// over the target's (blend_rgba8).
template <int N, Shading S, bool Srgb, bool BlockTerms, bool Small, bool Surface, bool Outputs, bool Blend, bool Queue>
std::uint64_t rasterize_triangle(const TileWork& work, const SetupTriangle& t, const DrawRecord& draw,
                                 [[maybe_unused]] const SurfaceSetup* surface,
                                 [[maybe_unused]] const OutputSetup* output, ShadeQueue<N>& queue) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    using M = simd::vbool<N>;
    static_assert(block_pixels % N == 0, "a block is a whole number of lane groups");
    constexpr int planes = plane_count<S, Surface>;

    const int x0 = max_int(t.min_x, work.x0), x1 = min_int(t.max_x + 1, work.x1);
    const int y0 = max_int(t.min_y, work.y0), y1 = min_int(t.max_y + 1, work.y1);
    if constexpr (Small)
        if (!edges_fit_int32(t, x0, y0))
            return rasterize_triangle<N, S, Srgb, false, false, Surface, Outputs, Blend, Queue>(work, t, draw, surface,
                                                                                                output, queue);
    [[maybe_unused]] const std::conditional_t<BlockTerms, LaneTerms<N, planes>, NoLaneTerms> terms(t);
    std::conditional_t<Small, SmallEdges<N>, BlockEdges> block_edges(t);
    const FragmentSlots<S, Srgb> slots(t);
    const std::span<const ShadeLight> lights = draw.shade.lights_in(work.lights);
    prepare_queue<N, S, Srgb, Surface>(queue, work, draw, Queue);
    [[maybe_unused]] std::uint32_t* const colors = work.target->colors();
    std::uint64_t shaded = 0;
    for (int py = y0 & ~(block_size - 1); py < y1; py += block_size) {
        // Only the lane groups holding rows of the triangle's bounds can
        // be covered; small triangles skip the rest of the block.
        const int first = (max_int(y0 - py, 0) * block_size) / N * N;
        const int last = (min_int(y1 - py, block_size) * block_size + N - 1) / N * N;
        const int first_px = x0 & ~(block_size - 1);
        for (int px = first_px; px < x1; px += block_size) {
            [[maybe_unused]] EdgeAtBlock edges;
            if constexpr (Small) {
                block_edges.place(t, px, py, first / block_size);
            } else {
                // A large triangle's blocks step along the row; a small
                // one's (a block or two) are placed afresh, which is faster
                // for them.
                if (!BlockTerms || px == first_px) block_edges.place(t, px, py);
                else block_edges.next_block();
                if (!block_edges.classify(edges)) continue;
            }
            // A tile an earlier batch drew copies a block from the image
            // when a triangle first reaches it (render_target.hpp).
            if (const std::uint64_t unloaded = work.target->unloaded_blocks(); unloaded != 0) {
                const int bit =
                    RenderTarget::block_bit((px - work.target->origin_x()) / block_size,
                                            (py - work.target->origin_y()) / block_size, work.target->blocks_x());
                if (unloaded >> bit & 1) work.target->load_block(bit);
            }
            if constexpr (Blend) work.target->compose_block(px, py, work.background->packed);
            // Blocks reaching past the image's right or bottom edge mask
            // those pixels (the target is padded to whole blocks).
            const bool clipped = px + block_size > work.width || py + block_size > work.height;
            [[maybe_unused]] float at_block[planes];
            if constexpr (BlockTerms) terms.at_block(px, py, at_block);
            float* depth = work.target->depth_block_at(px, py);
            std::uint32_t* color = work.target->color_block_at(px, py);
            for (int k = first; k < last; k += N) {
                const I lx = I::load(block_lanes.x + k), ly = I::load(block_lanes.y + k);
                // Edge e's change from the block's first pixel to these lanes.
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
                if (clipped) covered = covered & (I(px) + lx < I(work.width)) & (I(py) + ly < I(work.height));
                if (!any(covered)) continue;
                F fx, fy;
                if constexpr (!BlockTerms) {
                    fx = to_float(I(px) + lx) + F(t.offset_x);
                    fy = to_float(I(py) + ly) + F(t.offset_y);
                }
                const auto plane = [&](int i) {
                    if constexpr (BlockTerms) return F(at_block[i]) + F::load(terms.plane[i] + k);
                    else return evaluate<N>(t.*plane_equations[i], fx, fy);
                };
                // Clamped to [0, 1] (as D3D10 clamps to the viewport's
                // depth range): the plane, exact at the vertices, can round
                // a hair outside it between them (-5.9e-15 was seen).
                const F z = min(max(plane(0), F(0.0f)), F(1.0f));
                const M pass = covered & (z < F::load(depth + k));
                if (!any(pass)) continue;
                PerspectivePlanes<N> perspective;
                if constexpr (planes > 1) perspective = {plane(1), plane(2), plane(3)};
                if constexpr (Queue) {
                    store_masked(depth + k, pass, z);
                    enqueue<N, S, Surface>(queue, work, t, surface, draw, perspective, I(px) + lx, I(py) + ly,
                                           I(std::int32_t(color - colors)) + I::load(block_lanes.index + k), pass);
                    if constexpr (Outputs)
                        store_outputs<N, S>(*work.outputs, output, draw.object_id, perspective, px, py, k, clipped,
                                            pass);
                    shaded += popcount_mask(bits(pass));
                    continue;
                }
                if constexpr (Blend) {
                    const SurfaceColors<N> f =
                        surface_colors<N, S>(t, *surface, draw, lights, perspective, I(px) + lx, I(py) + ly, pass);
                    const I under = I::load(reinterpret_cast<const std::int32_t*>(color + k));
                    store_masked(color + k, f.kept, blend_rgba8<N, Srgb>(f, under, slots.table));
                    shaded += popcount_mask(bits(f.kept));
                    continue;
                } else if constexpr (Surface) {
                    const SurfaceFragments<N> f =
                        shade_surface<N, S, Srgb>(t, *surface, draw, lights, perspective, I(px) + lx, I(py) + ly, pass);
                    store_masked(depth + k, f.kept, z);
                    store_masked(color + k, f.kept, f.rgba);
                    if constexpr (Outputs)
                        store_outputs<N, S>(*work.outputs, output, draw.object_id, perspective, px, py, k, clipped,
                                            f.kept);
                    shaded += popcount_mask(bits(f.kept));
                    continue;
                }
                store_masked(depth + k, pass, z);
                store_masked(color + k, pass, shade_fragments<N, S, Srgb>(slots, draw, lights, perspective, pass));
                if constexpr (Outputs)
                    store_outputs<N, S>(*work.outputs, output, draw.object_id, perspective, px, py, k, clipped, pass);
                shaded += popcount_mask(bits(pass));
            }
        }
    }
    return shaded;
}

// Whether a triangle is evaluated from block terms: when its bounds hold at
// least 1024 pixels. A plane then costs one add per lane group, after four
// scalar operations per block and the terms' fill; a small triangle touches
// one or two lane groups of each block it reaches, so the fill and the
// per-block work are not repaid (docs/llvmpipe.md, "The kernel's measured
// choices", has the figures for this file). The choice depends on the
// triangle alone, so every ISA, tile and thread count evaluates a triangle
// the same way.
inline bool rasterize_large(const SetupTriangle& t) {
    return (t.max_x - t.min_x + 1) * (t.max_y - t.min_y + 1) >= 1024;
}

// A triangle's kernel by its size (rasterize_large) and, for a small one,
// whether its fragments queue (shade_queue.inl).
template <int N, Shading S, bool Srgb, bool Surface, bool Outputs, bool Blend>
std::uint64_t rasterize_sized(const TileWork& work, const SetupTriangle& t, const DrawRecord& draw,
                              const SurfaceSetup* surface, const OutputSetup* output, ShadeQueue<N>& queue) {
    if (rasterize_large(t))
        return rasterize_triangle<N, S, Srgb, true, false, Surface, Outputs, Blend, false>(work, t, draw, surface,
                                                                                           output, queue);
    constexpr bool small = small_edges<N, Blend>;
    if constexpr (queued_shading<S, Srgb, Surface, Blend>)
        if (queued_draw<Surface>(draw))
            return rasterize_triangle<N, S, Srgb, false, small, Surface, Outputs, Blend, true>(work, t, draw, surface,
                                                                                               output, queue);
    return rasterize_triangle<N, S, Srgb, false, small, Surface, Outputs, Blend, false>(work, t, draw, surface, output,
                                                                                        queue);
}

template <int N, Shading S, bool Surface, bool Outputs, bool Blend = false>
std::uint64_t rasterize_shaded(const TileWork& work, const SetupTriangle& t, const DrawRecord& draw,
                               const SurfaceSetup* surface, const OutputSetup* output, ShadeQueue<N>& queue) {
    if (draw.srgb) return rasterize_sized<N, S, true, Surface, Outputs, Blend>(work, t, draw, surface, output, queue);
    return rasterize_sized<N, S, false, Surface, Outputs, Blend>(work, t, draw, surface, output, queue);
}

template <int N, Shading S>
std::uint64_t rasterize_shaded(const TileWork& work, std::uint32_t index, const DrawRecord& draw,
                               ShadeQueue<N>& queue) {
    const SetupTriangle& t = work.setup[index];
    const SurfaceSetup* surface = draw.surface ? work.surface + index : nullptr;
    if (draw.blend) return rasterize_shaded<N, S, true, false, true>(work, t, draw, surface, nullptr, queue);
    if (work.outputs != nullptr && draw.outputs) {
        const OutputSetup* output = work.outputs->per_triangle() ? work.output_setup + index : nullptr;
        if (draw.surface) return rasterize_shaded<N, S, true, true>(work, t, draw, surface, output, queue);
        return rasterize_shaded<N, S, false, true>(work, t, draw, nullptr, output, queue);
    }
    if (draw.surface) return rasterize_shaded<N, S, true, false>(work, t, draw, surface, nullptr, queue);
    return rasterize_shaded<N, S, false, false>(work, t, draw, nullptr, nullptr, queue);
}

// Requests the first `bytes` of set-up triangle `t`, whose turn comes soon,
// line by line. Non-temporal: each is read by one tile alone (or a
// neighbour), and a line left in this core's cache would cost the front end
// an invalidation when it rewrites the chunk.
inline void prefetch_setup(const SetupTriangle& t, std::size_t bytes) {
    const auto* from = reinterpret_cast<const char*>(&t);
    for (std::size_t line = 0; line < bytes; line += 64) __builtin_prefetch(from + line, 0, 0);
}

template <int N>
std::uint64_t rasterize_tile_lanes(const TileWork& work) {
    // Set-up triangles written by other threads come from memory
    // (setup_list.hpp): the lines of the triangle after next are requested
    // now, so small triangles do not wait for each in turn (prefetch_setup).
    constexpr std::size_t ahead = 2;
    std::uint64_t shaded = 0;
    ShadeQueue<N> queue;
    const std::size_t count = work.triangles.size();
    for (std::size_t i = 0; i < count; ++i) {
        if (i + ahead < count) prefetch_setup(work.setup[work.triangles[i + ahead]], sizeof(SetupTriangle));
        const std::uint32_t index = work.triangles[i];
        const DrawRecord& draw = work.draws[work.setup[index].draw];
        switch (draw.shading) {
            case Shading::flat: shaded += rasterize_shaded<N, Shading::flat>(work, index, draw, queue); break;
            case Shading::gouraud: shaded += rasterize_shaded<N, Shading::gouraud>(work, index, draw, queue); break;
            case Shading::phong: shaded += rasterize_shaded<N, Shading::phong>(work, index, draw, queue); break;
        }
    }
    shade_waiting(queue, work, true);
    return shaded;
}
