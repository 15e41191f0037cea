#include "pipeline/render_target.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "simd/baseline.hpp"

namespace raster::pipeline {

void RenderTarget::resize(int width, int height) {
    blocks_x_ = (width + block_size - 1) / block_size;
    blocks_y_ = (height + block_size - 1) / block_size;
    const std::size_t n = std::size_t(blocks_x_) * blocks_y_ * block_pixels;
    color_.assign(n, 0u);
    depth_.assign(n, far_depth);
}

void RenderTarget::clear(std::uint32_t rgba, float depth) {
    std::fill(color_.begin(), color_.end(), rgba);
    std::fill(depth_.begin(), depth_.end(), depth);
}

template <class Fn>
void RenderTarget::for_each_run(int width, int height, Fn&& fn) const {
    const int rows = std::min(blocks_y_ * block_size, height - origin_y_);
    const int cols = std::min(blocks_x_ * block_size, width - origin_x_);
    for (int y = 0; y < rows; ++y) {
        const std::size_t image = std::size_t(origin_y_ + y) * width + origin_x_;
        for (int x = 0; x < cols; x += block_size) {
            const std::size_t pixel = (std::size_t(y / block_size) * blocks_x_ + x / block_size) * block_pixels +
                                      std::size_t(y % block_size) * block_size;
            fn(pixel, image + x, std::min(block_size, cols - x));
        }
    }
}

void RenderTarget::load(const Framebuffer& fb) {
    reloaded_ = true;
    if (blocks_x_ * blocks_y_ <= 64 && blocks_x_ % 2 == 0) {
        source_ = &fb;
        const int rows = std::min(blocks_y_, (fb.height() - origin_y_ + block_size - 1) / block_size);
        const int cols = std::min(blocks_x_, (fb.width() - origin_x_ + block_size - 1) / block_size);
        unloaded_ = 0;
        for (int by = 0; by < rows; ++by)
            for (int bx = 0; bx < cols; ++bx) unloaded_ |= std::uint64_t(1) << block_bit(bx, by, blocks_x_);
        return;
    }
    for_each_run(fb.width(), fb.height(),
                 [&](std::size_t pixel, std::size_t image, int count) { copy_run(fb, pixel, image, count); });
}

void RenderTarget::load_block(int bit) {
    unloaded_ &= ~(std::uint64_t(1) << bit);
    const int bx = bit % blocks_x_, by = bit / blocks_x_;
    const int x = origin_x_ + bx * block_size;
    const int rows = std::min(block_size, source_->height() - (origin_y_ + by * block_size));
    const int count = std::min(block_size, source_->width() - x);
    for (int r = 0; r < rows; ++r) {
        const std::size_t pixel = std::size_t(bit) * block_pixels + std::size_t(r) * block_size;
        const std::size_t image = std::size_t(origin_y_ + by * block_size + r) * source_->width() + x;
        copy_run(*source_, pixel, image, count);
    }
}

void RenderTarget::compose_block(int px, int py, std::uint32_t background) {
    const int bx = (px - origin_x_) / block_size & ~1, by = (py - origin_y_) / block_size;
    const std::uint64_t pair = std::uint64_t(3) << block_bit(bx, by, blocks_x_);
    if ((composed_blocks() & pair) == pair) return;
    composed_ |= pair;
    const std::size_t first = std::size_t(block_bit(bx, by, blocks_x_)) * block_pixels;
    for (std::size_t i = first; i < first + 2 * block_pixels; ++i)
        if (!(depth_[i] < far_depth)) color_[i] = background;
}

void RenderTarget::copy_run(const Framebuffer& fb, std::size_t pixel, std::size_t image, int count) {
    // A whole block row is a copy of constant size, inlined: a call to
    // memmove per 32-byte run was 7% of geometry_heavy's frame, whose
    // batches reload the tiles along their edges.
    if (count == block_size) {
        std::memcpy(color_.data() + pixel, fb.color() + image, block_size * sizeof(std::uint32_t));
        std::memcpy(depth_.data() + pixel, fb.depth() + image, block_size * sizeof(float));
        return;
    }
    std::copy_n(fb.color() + image, count, color_.data() + pixel);
    std::copy_n(fb.depth() + image, count, depth_.data() + pixel);
}

std::int32_t sample_reach(int samples) {
    int reach = 0;
    for (const SampleOffset o : sample_offsets(samples)) reach = std::max({reach, std::abs(o.x), std::abs(o.y)});
    return reach * 16;
}

void SampleBuffer::resize(int tiles, int workers, int tile_side, int samples) {
    samples_ = samples;
    tile_side_ = tile_side;
    tiles_ = tiles;
    const std::size_t count = std::size_t(tiles) + std::size_t(workers);
    const std::size_t n = count * std::size_t(tile_side) * std::size_t(tile_side) * std::size_t(samples);
    // Emptied first, so that a larger size allocates afresh and copies nothing.
    depth_.clear();
    rg_.clear();
    b_.clear();
    depth_.resize(n);
    rg_.resize(n);
    b_.resize(n);
    live_.assign(count, 0);
    composed_.assign(count, 0);
}

SampleTile SampleBuffer::tile(int index, int x, int y, std::uint64_t* touched) {
    const std::size_t first =
        std::size_t(index) * std::size_t(tile_side_) * std::size_t(tile_side_) * std::size_t(samples_);
    return {depth_.data() + first,
            rg_.data() + first,
            b_.data() + first,
            samples_,
            x,
            y,
            tile_side_ / block_size,
            live_.data() + index,
            touched,
            composed_.data() + index};
}

// Tiles no triangle touched go to the framebuffer with non-temporal stores
// where the CPU has them: an image is larger than the caches and is not read
// again this frame, so a normal store's read-for-ownership of each line
// would double the memory traffic. The fence orders them before another
// thread (or the caller, after the pool's barrier) reads the framebuffer.
void fill_rect(Framebuffer& fb, int x0, int y0, int x1, int y1, std::uint32_t rgba, float depth) {
    for (int y = y0; y < y1; ++y) {
        const std::size_t row = std::size_t(y) * fb.width() + x0;
        simd::baseline::stream_fill(fb.color() + row, rgba, std::size_t(x1 - x0));
        simd::baseline::stream_fill(fb.depth() + row, depth, std::size_t(x1 - x0));
    }
    simd::baseline::stream_fence();
}

}  // namespace raster::pipeline
