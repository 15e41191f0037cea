// Stage 6 storage: the color and depth buffers the rasterizer writes, kept
// block-linear (8x8 pixel blocks, each 64 contiguous pixels, blocks in
// row-major order) so one block is a few aligned SIMD loads and a 64x64 tile
// touches 8 contiguous runs of memory. resolve() converts to the row-major
// public Framebuffer.
#pragma once

#include <cstdint>
#include <vector>

#include "raster/framebuffer.hpp"

namespace raster::pipeline {

inline constexpr int block_size = 8;
inline constexpr int block_pixels = block_size * block_size;

class RenderTarget {
public:
    void resize(int width, int height);
    // Clears block rows [first, last); disjoint ranges may run at once.
    void clear(std::uint32_t rgba, float depth, int first_block_row, int last_block_row);
    void clear(std::uint32_t rgba, float depth) { clear(rgba, depth, 0, blocks_y_); }

    int blocks_x() const { return blocks_x_; }
    int blocks_y() const { return blocks_y_; }
    std::uint32_t* color_block(int bx, int by) { return color_.data() + offset(bx, by); }
    float* depth_block(int bx, int by) { return depth_.data() + offset(bx, by); }

    // Copies block rows [first, last) into `fb` (same size as this target).
    void resolve(Framebuffer& fb, int first_block_row, int last_block_row) const;

private:
    std::size_t offset(int bx, int by) const { return (std::size_t(by) * blocks_x_ + bx) * block_pixels; }

    int blocks_x_ = 0, blocks_y_ = 0;
    std::vector<std::uint32_t> color_;
    std::vector<float> depth_;
};

}  // namespace raster::pipeline
