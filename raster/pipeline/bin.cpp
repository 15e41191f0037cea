#include "pipeline/bin.hpp"

#include <algorithm>

namespace raster::pipeline {

void Bins::resize(int width, int height) {
    tiles_x_ = (width + tile_size - 1) / tile_size;
    tiles_y_ = (height + tile_size - 1) / tile_size;
    starts_.assign(std::size_t(tile_count()) + 1, 0u);
    cursor_.assign(std::size_t(tile_count()), 0u);
}

void Bins::build(std::span<const SetupTriangle> triangles) {
    std::fill(cursor_.begin(), cursor_.end(), 0u);
    if (rects_.size() < triangles.size()) rects_.resize(triangles.size());
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        const SetupTriangle& t = triangles[i];
        // Bounds are clamped to the image (setup.hpp), so never negative.
        const TileRect r{std::uint16_t(unsigned(t.min_x) / tile_size), std::uint16_t(unsigned(t.min_y) / tile_size),
                         std::uint16_t(unsigned(t.max_x) / tile_size), std::uint16_t(unsigned(t.max_y) / tile_size)};
        rects_[i] = r;
        for (int ty = r.y0; ty <= r.y1; ++ty)
            for (int tx = r.x0; tx <= r.x1; ++tx) ++cursor_[std::size_t(ty * tiles_x_ + tx)];
    }
    std::uint32_t total = 0;
    for (int tile = 0; tile < tile_count(); ++tile) {
        starts_[tile] = total;
        total += cursor_[tile];
        cursor_[tile] = starts_[tile];
    }
    starts_[tile_count()] = total;
    if (entries_.size() < total) entries_.resize(total);
    for (std::uint32_t i = 0; i < triangles.size(); ++i) {
        const TileRect r = rects_[i];
        for (int ty = r.y0; ty <= r.y1; ++ty)
            for (int tx = r.x0; tx <= r.x1; ++tx) entries_[cursor_[std::size_t(ty * tiles_x_ + tx)]++] = i;
    }
}

}  // namespace raster::pipeline
