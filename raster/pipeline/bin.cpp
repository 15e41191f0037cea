#include "pipeline/bin.hpp"

#include <algorithm>

namespace raster::pipeline {

void Bins::resize(int width, int height) {
    tiles_x_ = (width + tile_size - 1) / tile_size;
    tiles_y_ = (height + tile_size - 1) / tile_size;
    starts_.assign(std::size_t(tile_count()) + 1, 0u);
    cursor_.assign(std::size_t(tile_count()), 0u);
    occupied_.assign((std::size_t(tile_count()) + 63) / 64, 0u);
}

void Bins::clear() {
    std::fill(cursor_.begin(), cursor_.end(), 0u);
    added_ = 0;
}

void Bins::grow() {
    // Geometric, until it holds the most triangles a chunk has had.
    rects_.resize(std::max<std::size_t>(64, 2 * rects_.size()));
}

void Bins::build() {
    std::uint32_t total = 0;
    std::fill(occupied_.begin(), occupied_.end(), 0u);
    for (int tile = 0; tile < tile_count(); ++tile) {
        starts_[tile] = total;
        total += cursor_[tile];
        if (cursor_[tile] != 0) occupied_[std::size_t(tile) / 64] |= std::uint64_t{1} << (tile % 64);
        cursor_[tile] = starts_[tile];
    }
    starts_[tile_count()] = total;
    if (entries_.size() < total) entries_.resize(total);
    for (std::uint32_t i = 0; i < added_; ++i) {
        const TileRange r = rects_[i];
        if (r.x0 == r.x1 && r.y0 == r.y1) {  // one tile, as in add()
            entries_[cursor_[std::size_t(r.y0 * tiles_x_ + r.x0)]++] = i;
            continue;
        }
        for (int ty = r.y0; ty <= r.y1; ++ty)
            for (int tx = r.x0; tx <= r.x1; ++tx) entries_[cursor_[std::size_t(ty * tiles_x_ + tx)]++] = i;
    }
}

void Bins::build(std::span<const SetupTriangle> triangles) {
    clear();
    for (const SetupTriangle& t : triangles) add(t);
    build();
}

}  // namespace raster::pipeline
