// Stage 4a, binning: set-up triangles are listed per 64x64-pixel screen tile,
// in submission order, so that each tile can later be rasterized on its own
// (its color and depth stay in cache, and tiles are independent work items)
// while still applying its triangles in order: the image does not depend on
// the order tiles are processed in.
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
    // Empties every bin, keeping capacity (no allocation once warm).
    void clear();
    void add(const SetupTriangle& triangle, std::uint32_t index);

    int tiles_x() const { return tiles_x_; }
    int tiles_y() const { return tiles_y_; }
    std::span<const std::uint32_t> tile(int tx, int ty) const { return bins_[std::size_t(ty) * tiles_x_ + tx]; }

private:
    int tiles_x_ = 0, tiles_y_ = 0;
    std::vector<std::vector<std::uint32_t>> bins_;
};

}  // namespace raster::pipeline
