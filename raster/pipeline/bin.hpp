// Stage 4a, binning: set-up triangles are listed per 64x64-pixel screen tile,
// in submission order, so that each tile can later be rasterized on its own
// (its color and depth stay in cache, and tiles are independent work items)
// while still applying its triangles in order: the image does not depend on
// the order tiles are processed in.
//
// One Bins indexes one chunk of set-up triangles (see renderer.cpp): the
// lists are built in one pass after the chunk is complete, as a counting sort
// by tile into one flat array (compressed rows), which keeps each list in
// triangle order and needs no per-tile vector. 64 pixels: a tile's color and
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
    // Lists triangles[i] under every tile its bounds touch, for i in order.
    // Reuses its storage: no allocation once it has held as many entries.
    void build(std::span<const SetupTriangle> triangles);

    int tiles_x() const { return tiles_x_; }
    int tiles_y() const { return tiles_y_; }
    int tile_count() const { return tiles_x_ * tiles_y_; }
    // Indices into the span given to build(), ascending.
    std::span<const std::uint32_t> tile(int index) const {
        return {entries_.data() + starts_[index], entries_.data() + starts_[index + 1]};
    }

private:
    int tiles_x_ = 0, tiles_y_ = 0;
    std::vector<std::uint32_t> starts_;   // tile_count() + 1 offsets into entries_
    std::vector<std::uint32_t> cursor_;   // per tile, while filling
    std::vector<std::uint32_t> entries_;  // grows, never shrinks

    // A triangle's tiles, inclusive: the second pass reads these, 8 bytes a
    // triangle, instead of the set-up triangles' bounds at a 200-byte stride.
    struct TileRect {
        std::uint16_t x0, y0, x1, y1;  // at most 16384 / tile_size = 256 tiles a side
    };
    std::vector<TileRect> rects_;  // per triangle; grows, never shrinks
};

}  // namespace raster::pipeline
