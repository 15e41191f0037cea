// Stage 4a, binning: set-up triangles are listed per 64x64-pixel screen tile,
// in submission order, so that each tile can later be rasterized on its own
// (its color and depth stay in cache, and tiles are independent work items)
// while still applying its triangles in order: the image does not depend on
// the order tiles are processed in.
//
// One Bins indexes one chunk of set-up triangles (see batch.hpp): each
// triangle's tiles are counted as it is set up, and the lists are built in
// one pass after the chunk is complete, as a counting sort by tile into one
// flat array (compressed rows), which keeps each list in triangle order and
// needs no per-tile vector. 64 pixels: a tile's color and
// depth (32 KiB) fit in L1/L2, and a 1080p frame still has 510 tiles to
// balance across threads.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "pipeline/setup.hpp"

namespace raster::pipeline {

inline constexpr int tile_size = 64;  // pixels; a multiple of the 8x8 block

class Bins {
public:
    void resize(int width, int height);
    // Forgets every triangle added.
    void clear();
    // Counts the next triangle under every tile its bounds touch. Setup calls
    // it as it writes each triangle (assemble.hpp), while the bounds are in
    // cache.
    // Inline: it runs for every set-up triangle.
    void add(const SetupTriangle& t) {
        if (added_ == rects_.size()) grow();
        // Bounds are clamped to the image (setup.hpp), so never negative.
        const TileRange r{std::uint16_t(unsigned(t.min_x) / tile_size), std::uint16_t(unsigned(t.min_y) / tile_size),
                          std::uint16_t(unsigned(t.max_x) / tile_size), std::uint16_t(unsigned(t.max_y) / tile_size)};
        rects_[added_++] = r;
        // Most triangles of a mesh lie in one tile: no loop for them.
        if (r.x0 == r.x1 && r.y0 == r.y1) {
            ++cursor_[std::size_t(r.y0 * tiles_x_ + r.x0)];
            return;
        }
        for (int ty = r.y0; ty <= r.y1; ++ty)
            for (int tx = r.x0; tx <= r.x1; ++tx) ++cursor_[std::size_t(ty * tiles_x_ + tx)];
    }
    // Lists the i-th triangle added under every tile it touches, for i in order.
    // Reuses its storage: no allocation once it has held as many entries.
    void build();
    // clear(), add() for each of `triangles`, build().
    void build(std::span<const SetupTriangle> triangles);

    int tiles_x() const { return tiles_x_; }
    int tiles_y() const { return tiles_y_; }
    int tile_count() const { return tiles_x_ * tiles_y_; }
    // Indices into the span given to build(), ascending.
    std::span<const std::uint32_t> tile(int index) const {
        return {entries_.data() + starts_[index], entries_.data() + starts_[index + 1]};
    }
    // Since build(): bit t % 64 of word t / 64 is set iff tile(t) is not
    // empty, so a frame's busy tiles are found a word of 64 tiles at a time.
    std::span<const std::uint64_t> occupied() const { return occupied_; }

private:
    void grow();

    int tiles_x_ = 0, tiles_y_ = 0;
    std::vector<std::uint32_t> starts_;    // tile_count() + 1 offsets into entries_
    std::vector<std::uint32_t> cursor_;    // per tile, while filling
    std::vector<std::uint32_t> entries_;   // grows, never shrinks
    std::vector<std::uint64_t> occupied_;  // a bit per tile

    // A triangle's tiles, inclusive: build() reads these, 8 bytes a
    // triangle, instead of the set-up triangles' bounds at a 192-byte stride.
    struct TileRange {
        std::uint16_t x0, y0, x1, y1;  // at most max_image_side / tile_size = 256 tiles a side
    };
    std::vector<TileRange> rects_;  // per triangle added; grows, never shrinks
    std::size_t added_ = 0;
};

}  // namespace raster::pipeline
