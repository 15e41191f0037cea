#include "pipeline/render_target.hpp"

#include <algorithm>
#include <cstring>

namespace raster::pipeline {

void RenderTarget::resize(int width, int height) {
    blocks_x_ = (width + block_size - 1) / block_size;
    blocks_y_ = (height + block_size - 1) / block_size;
    const std::size_t n = std::size_t(blocks_x_) * blocks_y_ * block_pixels;
    color_.assign(n, 0u);
    depth_.assign(n, 1.0f);
}

void RenderTarget::clear(std::uint32_t rgba, float depth, int first_block_row, int last_block_row) {
    const std::size_t first = offset(0, first_block_row), last = offset(0, last_block_row);
    std::fill(color_.begin() + first, color_.begin() + last, rgba);
    std::fill(depth_.begin() + first, depth_.begin() + last, depth);
}

void RenderTarget::resolve(Framebuffer& fb, int first_block_row, int last_block_row) const {
    const int width = fb.width(), height = fb.height();
    for (int by = first_block_row; by < last_block_row; ++by) {
        const int rows = std::min(block_size, height - by * block_size);
        for (int bx = 0; bx < blocks_x_; ++bx) {
            const int cols = std::min(block_size, width - bx * block_size);
            const std::size_t src = offset(bx, by);
            for (int r = 0; r < rows; ++r) {
                const std::size_t dst = std::size_t(by * block_size + r) * width + bx * block_size;
                std::memcpy(fb.color() + dst, color_.data() + src + r * block_size, cols * sizeof(std::uint32_t));
                std::memcpy(fb.depth() + dst, depth_.data() + src + r * block_size, cols * sizeof(float));
            }
        }
    }
}

}  // namespace raster::pipeline
