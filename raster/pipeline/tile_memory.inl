// The tile target's two passes over memory, written once over N-wide lanes
// and compiled per ISA with the rasterizer (included by each
// pipeline/isa/*.cpp after rasterize.inl, inside its namespace): clearing
// its depth before a tile's first batch, and stage 6, writing the drawn tile
// into the framebuffer's rows. Compiled for the baseline ISA they were a
// third of gouraud_lowpoly's frame at 1 thread (perf: store 28%, clear
// 5%), 16-byte stores where the wide ISAs store whole 64-byte lines.
//
// The store also clears the target's depth behind it, a block row at a
// time while the row is still in cache, so the next tile the target takes
// needs no clear of its own: a separate clear at the start of that tile had
// its stores wait behind the lines just streamed out (gouraud_lowpoly at 1
// thread: clear 7% of the frame; in the store, 0.665 -> 0.645 ms).

// Depth to far_depth over block rows [first, last) of the target. Color is
// not cleared: see store_tile_lanes.
template <int N>
void clear_depth_block_rows(RenderTarget& tile, int first, int last) {
    const std::size_t row_pixels = std::size_t(tile.blocks_x()) * block_pixels;
    float* depth = tile.depth_block_at(tile.origin_x(), tile.origin_y()) + std::size_t(first) * row_pixels;
    const simd::vfloat<N> far(far_depth);
    // Whole blocks of 64 pixels: a whole number of vectors at every width.
    for (std::size_t k = 0, n = std::size_t(last - first) * row_pixels; k < n; k += N) far.store(depth + k);
}

template <int N>
void clear_tile_depth_lanes(RenderTarget& tile) {
    clear_depth_block_rows<N>(tile, 0, tile.blocks_y());
}

// A pixel whose depth is still far_depth gets `background`: the tile's
// depth was cleared to it and a fragment passes the test (LESS) only if it
// is nearer, so no triangle drew there and its color was never cleared;
// except in the blocks a blend draw composed (render_target.hpp), whose
// colors are copied as they are.
//
// Rows leave as whole-vector non-temporal stores (a full line per store at
// width 16): the image is larger than the caches and is not read again
// this frame, and a streamed line skips the read-for-ownership a normal
// store makes. Rows that do not start on a vector boundary (small
// framebuffers, which are not huge-page aligned, or odd widths) take
// unaligned plain stores; the part of a row short of a whole vector, per
// pixel.
template <int N>
void store_tile_lanes(RenderTarget& tile, Framebuffer& fb, std::uint32_t background, bool keep_depth) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    static_assert(block_size % N == 0 || N == 2 * block_size, "a vector holds whole block rows or parts of one");
    const int x0 = tile.origin_x(), y0 = tile.origin_y();
    const int rows = min_int(tile.blocks_y() * block_size, fb.height() - y0);
    const int cols = min_int(tile.blocks_x() * block_size, fb.width() - x0);
    const I fill(static_cast<std::int32_t>(background));
    // The blocks of a reloaded tile no triangle reached hold the image's
    // pixels already and are left out (render_target.hpp). A vector of 16
    // spans two blocks: one such beside a drawn one is copied in first.
    if constexpr (N > block_size) {
        for (std::uint64_t pairs = tile.unloaded_blocks(); pairs != 0;) {
            const int bit = __builtin_ctzll(pairs), partner = bit ^ 1;
            pairs &= ~(std::uint64_t(3) << (bit & ~1));
            if ((tile.unloaded_blocks() >> partner & 1) == 0) tile.load_block(bit);
        }
    }
    const std::uint64_t unloaded = tile.unloaded_blocks(), composed = tile.composed_blocks();
    const std::uint64_t row_mask =
        tile.blocks_x() >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << tile.blocks_x()) - 1;
    for (int y = 0; y < rows; ++y) {
        const int py = y0 + y;
        const std::uint64_t row_unloaded = unloaded >> (y / block_size * tile.blocks_x()) & row_mask;
        const std::uint64_t row_composed = composed >> (y / block_size * tile.blocks_x()) & row_mask;
        const std::size_t row = std::size_t(py) * std::size_t(fb.width()) + std::size_t(x0);
        // uint32 and int32 may alias each other; depth stays float.
        auto* color = reinterpret_cast<std::int32_t*>(fb.color() + row);
        float* depth = fb.depth() + row;
        const bool aligned = (reinterpret_cast<std::uintptr_t>(color) | reinterpret_cast<std::uintptr_t>(depth)) %
                                 (sizeof(std::int32_t) * N) ==
                             0;
        const std::int32_t* color_in = reinterpret_cast<const std::int32_t*>(tile.color_row(py));
        const float* depth_in = tile.depth_row(py);
        int x = 0;
        for (; x + N <= cols; x += N) {
            if (row_unloaded >> (x / block_size) & 1) continue;
            const std::size_t at = RenderTarget::row_pixel(x);
            F d;
            I c;
            if constexpr (N > block_size) {
                d = F::load_halves(depth_in + at, depth_in + at + block_pixels);
                c = I::load_halves(color_in + at, color_in + at + block_pixels);
            } else {
                d = F::load(depth_in + at);
                c = I::load(color_in + at);
            }
            const I out = row_composed >> (x / block_size) & 1 ? c : select(d < F(far_depth), c, fill);
            if (aligned) {
                out.stream(color + x);
                if (keep_depth) d.stream(depth + x);
            } else {
                out.store(color + x);
                if (keep_depth) d.store(depth + x);
            }
        }
        for (; x < cols; ++x) {
            if (row_unloaded >> (x / block_size) & 1) continue;
            const std::size_t at = RenderTarget::row_pixel(x);
            const bool kept = depth_in[at] < far_depth || (row_composed >> (x / block_size) & 1);
            color[x] = kept ? color_in[at] : static_cast<std::int32_t>(background);
            if (keep_depth) depth[x] = depth_in[at];
        }
        // A block row read in full is cleared for the target's next tile
        // while it is still in cache.
        if (y % block_size == block_size - 1) clear_depth_block_rows<N>(tile, y / block_size, y / block_size + 1);
    }
    clear_depth_block_rows<N>(tile, rows / block_size, tile.blocks_y());
    tile.forget_unloaded();
    // Streamed stores are weakly ordered: fenced before another thread (or
    // the caller, after the pool's barrier) reads the framebuffer.
    simd::stream_fence();
}

// Resolves a multisampled tile into the framebuffer's pixels (the docs/
// scene-format.md rule): the mean of the samples' premultiplied linear
// RGBA, a sample whose depth is still far_depth (in a block a blend draw
// composed, whose `b` is background_sample) holding the background;
// alpha divided out; sRGB-encoded if `background.srgb`; rounded to 8 bits.
// Sums of 16-bit samples and the counts are whole numbers below 2^24, so
// exact in float, and the rest is the same float operations at every
// width: every ISA resolves to the same bits. Where keep_depth, the pixel's
// depth is its nearest sample's. A pixel no triangle reached is the packed
// background exactly, as in a single-sample frame.
//
// With `keep` (a tile drawn in a worker's scratch tile, SampleBuffer), the
// samples it reads are also streamed there, and its live and composed
// blocks become the tile's: a line streamed skips the read a normal store
// makes, and the image's tiles are larger than the caches.
template <int N>
void resolve_tile_lanes(const SampleTile& tile, Framebuffer& fb, const ResolveBackground& background, bool keep_depth,
                        const SampleTile* keep) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    const int rows = min_int(tile.blocks_side * block_size, fb.height() - tile.origin_y);
    const int cols = min_int(tile.blocks_side * block_size, fb.width() - tile.origin_x);
    const F count(float(tile.samples)), alpha_scale(255.0f / float(tile.samples)), unorm(65535.0f);
    const F bg_alpha(background.alpha);
    const I low16(0xffff);
    const SrgbTable& table = srgb_table();
    alignas(64) std::int32_t color[block_pixels];
    alignas(64) float depth[block_pixels];
    for (std::uint64_t blocks = *tile.touched; blocks != 0; blocks &= blocks - 1) {
        const int bit = __builtin_ctzll(blocks);
        const int bx = bit % tile.blocks_side, by = bit / tile.blocks_side;
        if (bx * block_size >= cols || by * block_size >= rows) continue;
        const int px = tile.origin_x + bx * block_size, py = tile.origin_y + by * block_size;
        const std::size_t block = std::size_t(bit) * std::size_t(tile.samples) * block_pixels;
        if ((*tile.live >> bit & 1) == 0) {
            // No triangle reached it this frame.
            for (int k = 0; k < block_pixels; ++k) {
                color[k] = static_cast<std::int32_t>(background.packed);
                depth[k] = far_depth;
            }
        } else {
            const bool composed = *tile.composed >> bit & 1;
            for (int k = 0; k < block_pixels; k += N) {
                // `opacity`: the drawn samples' alpha, in 16-bit unorm units
                // (65535 each but for blended ones).
                F r(0.0f), g(0.0f), b(0.0f), covered(0.0f), opacity(0.0f), nearest(far_depth);
                if (!composed) {
                    // Only opaque draws reached the block: every drawn
                    // sample's `b` is B alone and its opacity 65535. Sums of
                    // whole numbers, so the same bits as the float sums below.
                    I ri(0), gi(0), bi(0), count_drawn(0);
                    for (int s = 0; s < tile.samples; ++s) {
                        const std::size_t at = block + std::size_t(s) * block_pixels + std::size_t(k);
                        const F d = F::load(tile.depth + at);
                        const simd::vbool<N> drawn = d < F(far_depth);
                        const I rg = select(drawn, I::load(reinterpret_cast<const std::int32_t*>(tile.rg + at)), I(0));
                        ri = ri + (rg & low16);
                        gi = gi + ((rg >> 16) & low16);
                        bi = bi + select(drawn, I::load(reinterpret_cast<const std::int32_t*>(tile.b + at)), I(0));
                        count_drawn = count_drawn + select(drawn, I(1), I(0));
                        nearest = min(nearest, d);
                    }
                    r = to_float(ri);
                    g = to_float(gi);
                    b = to_float(bi);
                    covered = to_float(count_drawn);
                    opacity = covered * unorm;
                } else {
                    for (int s = 0; s < tile.samples; ++s) {
                        const std::size_t at = block + std::size_t(s) * block_pixels + std::size_t(k);
                        const F d = F::load(tile.depth + at);
                        const I rg = I::load(reinterpret_cast<const std::int32_t*>(tile.rg + at));
                        const I blue = I::load(reinterpret_cast<const std::int32_t*>(tile.b + at));
                        // background_sample is -1 as an int32: the only word >= -1 and < 0.
                        const simd::vbool<N> drawn = andnot(blue >= I(-1), simd::vbool<N>(true)) | (blue >= I(0));
                        r += select(drawn, to_float(rg & low16), F(0.0f));
                        g += select(drawn, to_float((rg >> 16) & low16), F(0.0f));
                        b += select(drawn, to_float(blue & low16), F(0.0f));
                        covered += select(drawn, F(1.0f), F(0.0f));
                        opacity += select(drawn, unorm - to_float((blue >> 16) & low16), F(0.0f));
                        nearest = min(nearest, d);
                    }
                }
                const F uncovered = count - covered;
                // In samples; exactly `covered` when no sample is blended.
                const F alpha = opacity / unorm + uncovered * bg_alpha;
                const simd::vbool<N> visible = alpha > F(0.0f);
                const F inverse = select(visible, F(1.0f) / (alpha * unorm), F(0.0f));
                const auto straight = [&](F sum, float bg) { return saturate((sum + uncovered * F(bg)) * inverse); };
                const F sr = straight(r, background.r), sg = straight(g, background.g), sb = straight(b, background.b);
                I rgb;
                if (background.srgb) {
                    const simd::vbool<N> live(true);
                    rgb = srgb_encode8<N>(sr, table, live) | (srgb_encode8<N>(sg, table, live) << 8) |
                          (srgb_encode8<N>(sb, table, live) << 16);
                } else {
                    const F scale(255.0f);
                    rgb = round_to_int(sr * scale) | (round_to_int(sg * scale) << 8) | (round_to_int(sb * scale) << 16);
                }
                const I packed = rgb | (round_to_int(alpha * alpha_scale) << 24);
                select(covered > F(0.0f), packed, I(static_cast<std::int32_t>(background.packed))).store(color + k);
                nearest.store(depth + k);
            }
            // One array at a time in address order, each line whole before
            // the next: narrower vectors streamed to many lines at once
            // leave lines partly written (docs/llvmpipe.md).
            if (keep != nullptr) {
                const std::size_t end = block + std::size_t(tile.samples) * block_pixels;
                for (std::size_t i = block; i < end; i += N) F::load(tile.depth + i).stream(keep->depth + i);
                const auto stream_words = [&](const std::uint32_t* from, std::uint32_t* to) {
                    for (std::size_t i = block; i < end; i += N)
                        I::load(reinterpret_cast<const std::int32_t*>(from + i))
                            .stream(reinterpret_cast<std::int32_t*>(to + i));
                };
                stream_words(tile.rg, keep->rg);
                stream_words(tile.b, keep->b);
            }
        }
        {
            const int height = min_int(block_size, rows - by * block_size);
            const int width = min_int(block_size, cols - bx * block_size);
            for (int y = 0; y < height; ++y) {
                const std::size_t row = std::size_t(py + y) * std::size_t(fb.width()) + std::size_t(px);
                for (int x = 0; x < width; ++x) {
                    fb.color()[row + std::size_t(x)] = static_cast<std::uint32_t>(color[y * block_size + x]);
                    if (keep_depth) fb.depth()[row + std::size_t(x)] = depth[y * block_size + x];
                }
            }
        }
    }
    if (keep != nullptr) {
        *keep->live = *tile.live;
        *keep->composed = *tile.composed;
        simd::stream_fence();
    }
}
