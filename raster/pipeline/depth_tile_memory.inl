// The shadow-map tile's passes over memory (shadow_map.hpp), written once
// over N-wide lanes and included by each pipeline/isa/*.cpp after
// rasterize.inl: clearing a worker's tile texels to 1 before its first
// triangle, and, once drawn, copying them into the map's rows with the map's
// border (shadow_lookup.hpp) and writing the tile's summary squares
// (ShadowLookup::summary) while the tile is still in the L1 cache. Compiled
// for the baseline ISA they were a third of the map pass (16-byte stores and
// a call per 8-texel block row, where the wide ISAs move whole lines). Both
// copy and summarize exact values, so every ISA writes the same bits.

// Every texel of the tile to 1 (nothing drawn), whole blocks.
template <int N>
void clear_depth_tile_lanes(const DepthTileWork& work) {
    const simd::vfloat<N> far(1.0f);
    const std::size_t count =
        std::size_t((work.y1 - work.y0 + block_size - 1) / block_size) * std::size_t(work.blocks_x) * block_pixels;
    for (std::size_t k = 0; k < count; k += N) far.store(work.texels + k);
}

// The least and greatest of a whole 8x8 block's texels, none NaN or -0
// (the kernel clamps depth with max(z, 0), which gives +0 for -0): such
// floats order as their bits do, so at 16 lanes the integer reductions of
// the lanes' bits serve.
template <int N>
void block_bounds(const float* block, float& lo, float& hi) {
    using F = simd::vfloat<N>;
    F l = F::load(block), h = l;
    for (int k = N; k < block_pixels; k += N) {
        const F v = F::load(block + k);
        l = min(l, v);
        h = max(h, v);
    }
    if constexpr (N == 16) {
        const simd::vbool<N> all(true);
        lo = std::bit_cast<float>(reduce_min(as_int(l), all));
        hi = std::bit_cast<float>(reduce_max(as_int(h), all));
    } else {
        alignas(64) float at_lo[N], at_hi[N];
        l.store(at_lo);
        h.store(at_hi);
        lo = at_lo[0], hi = at_hi[0];
        for (int k = 1; k < N; ++k) lo = std::min(lo, at_lo[k]), hi = std::max(hi, at_hi[k]);
    }
}

// Writes the summary squares of the tile into map.summary: each square is
// whole 8x8 blocks of the tile (whose origin is a multiple of the square's
// side: shadow_map.cpp), or the part of them inside the map. A tile
// no triangle reached (`drawn` false) is all 1 without reading it.
template <int N>
void summarize_depth_tile(const DepthTileWork& work, bool drawn, const DepthMapView& map) {
    static_assert(shadow_summary_tile % block_size == 0);
    for (int y = work.y0; y < work.y1; y += block_size)
        for (int x = work.x0; x < work.x1; x += block_size) {
            float lo = 1.0f, hi = 1.0f;
            if (drawn) {
                const float* block =
                    work.texels +
                    std::size_t((y - work.y0) / block_size * work.blocks_x + (x - work.x0) / block_size) * block_pixels;
                if (x + block_size <= work.x1 && y + block_size <= work.y1) {
                    block_bounds<N>(block, lo, hi);
                } else {
                    lo = hi = block[0];
                    for (int by = 0; by < min_int(block_size, work.y1 - y); ++by)
                        for (int bx = 0; bx < min_int(block_size, work.x1 - x); ++bx) {
                            lo = std::min(lo, block[by * block_size + bx]);
                            hi = std::max(hi, block[by * block_size + bx]);
                        }
                }
            }
            float* square = map.summary + 2 * (std::size_t(y / shadow_summary_tile) * std::size_t(map.summary_columns) +
                                               std::size_t(x / shadow_summary_tile));
            // The square's first block sets it, the others widen it.
            const bool first = x % shadow_summary_tile == 0 && y % shadow_summary_tile == 0;
            square[0] = first ? lo : std::min(square[0], lo);
            square[1] = first ? hi : std::max(square[1], hi);
        }
}

// Copies the tile into its rows of the map, and a tile on the map's edge
// also writes the border beyond it (and, on the right, the slack after
// that), so the tiles together write every float of the map the lookup
// reads once; then its summary. A tile no triangle reached is written as 1
// without reading it. Whole vectors of a row go with non-temporal stores
// (a line a store at 16 lanes; the map's rows start on lines and tiles on
// multiples of 64 texels, so every such store is aligned): the map is
// larger than the L2 cache, and a plain store would read each line first.
template <int N>
void store_depth_tile_lanes(const DepthTileWork& work, bool drawn, const DepthMapView& map) {
    using F = simd::vfloat<N>;
    static_assert(block_size % N == 0 || N == 2 * block_size, "a vector holds whole block rows or parts of one");
    const int n = work.size, stride = map.stride;
    const int left = work.x0 == 0 ? -shadow_border : work.x0;
    const int right = work.x1 == n ? stride - shadow_row_start : work.x1;
    const F far(1.0f);
    for (int y = work.y0; y < work.y1; ++y) {
        float* row = map.texels + shadow_texel(0, y, stride);
        const float* from = work.texels + std::size_t((y - work.y0) / block_size * work.blocks_x) * block_pixels +
                            std::size_t(y % block_size) * block_size;
        // Texel x of this row in the tile: its block, then its column there.
        const auto at = [&](int x) {
            return from + std::size_t((x - work.x0) / block_size) * block_pixels + std::size_t(x % block_size);
        };
        int x = work.x0;
        for (; x + N <= work.x1; x += N) {
            F v = far;
            if (drawn) {
                if constexpr (N > block_size) v = F::load_halves(at(x), at(x) + block_pixels);
                else v = F::load(at(x));
            }
            v.stream(row + x);
        }
        for (; x < work.x1; ++x) row[x] = drawn ? *at(x) : 1.0f;
        // Only on the map's edges: row[0] and row[n - 1] are other tiles'
        // texels, a cache miss each for a tile inside the map.
        if (left < work.x0) std::fill(row + left, row + work.x0, row[0]);
        if (work.x1 < right) std::fill(row + work.x1, row + right, row[n - 1]);
    }
    const auto repeat = [&](int from, int first, int last) {
        for (int y = first; y < last; ++y)
            std::copy(map.texels + shadow_texel(left, from, stride), map.texels + shadow_texel(right, from, stride),
                      map.texels + shadow_texel(left, y, stride));
    };
    if (work.y0 == 0) repeat(0, -shadow_border, 0);
    if (work.y1 == n) repeat(n - 1, n, n + shadow_border);
    simd::stream_fence();
    summarize_depth_tile<N>(work, drawn, map);
}
