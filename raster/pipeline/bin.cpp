#include "pipeline/bin.hpp"

namespace raster::pipeline {

void Bins::resize(int width, int height) {
    tiles_x_ = (width + tile_size - 1) / tile_size;
    tiles_y_ = (height + tile_size - 1) / tile_size;
    bins_.assign(std::size_t(tiles_x_) * tiles_y_, {});
}

void Bins::clear() {
    for (auto& bin : bins_) bin.clear();
}

void Bins::add(const SetupTriangle& t, std::uint32_t index) {
    for (int ty = t.min_y / tile_size; ty <= t.max_y / tile_size; ++ty)
        for (int tx = t.min_x / tile_size; tx <= t.max_x / tile_size; ++tx)
            bins_[std::size_t(ty) * tiles_x_ + tx].push_back(index);
}

}  // namespace raster::pipeline
