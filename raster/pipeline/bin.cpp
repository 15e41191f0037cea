#include "pipeline/bin.hpp"

#include <algorithm>

namespace raster::pipeline {

namespace {

// Calls fn(tile index) for every tile the triangle's pixel bounds touch.
template <class Fn>
void for_each_tile(const SetupTriangle& t, int tiles_x, Fn&& fn) {
    for (int ty = t.min_y / tile_size; ty <= t.max_y / tile_size; ++ty)
        for (int tx = t.min_x / tile_size; tx <= t.max_x / tile_size; ++tx) fn(ty * tiles_x + tx);
}

}  // namespace

void Bins::resize(int width, int height) {
    tiles_x_ = (width + tile_size - 1) / tile_size;
    tiles_y_ = (height + tile_size - 1) / tile_size;
    starts_.assign(std::size_t(tile_count()) + 1, 0u);
    cursor_.assign(std::size_t(tile_count()), 0u);
}

void Bins::build(std::span<const SetupTriangle> triangles) {
    std::fill(cursor_.begin(), cursor_.end(), 0u);
    for (const SetupTriangle& t : triangles) for_each_tile(t, tiles_x_, [&](int tile) { ++cursor_[tile]; });
    std::uint32_t total = 0;
    for (int tile = 0; tile < tile_count(); ++tile) {
        starts_[tile] = total;
        total += cursor_[tile];
        cursor_[tile] = starts_[tile];
    }
    starts_[tile_count()] = total;
    if (entries_.size() < total) entries_.resize(total);
    for (std::uint32_t i = 0; i < triangles.size(); ++i)
        for_each_tile(triangles[i], tiles_x_, [&](int tile) { entries_[cursor_[tile]++] = i; });
}

}  // namespace raster::pipeline
