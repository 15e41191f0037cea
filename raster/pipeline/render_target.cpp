#include "pipeline/render_target.hpp"

#include <algorithm>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace raster::pipeline {

namespace {

// Pixels go to the framebuffer with non-temporal stores where the CPU has
// them (SSE2, every x86-64): an image is larger than the caches and is not
// read again this frame, so a normal store's read-for-ownership of each line
// would double the memory traffic. Both kinds of store give the same bytes.
// A block row (8 pixels, 32 bytes) streams when it starts 16-byte aligned,
// as every one does when the image width is a multiple of 4; the rest (the
// image's right edge, odd widths) are plain stores.
// Stores a run of `count` pixels: depth as it is, and color where depth is
// below 1, `background` elsewhere (see RenderTarget::store).
void stream_run(std::uint32_t* color_dst, float* depth_dst, const std::uint32_t* color, const float* depth, int count,
                std::uint32_t background) {
    static_assert(block_size == 8);
#if defined(__SSE2__)
    if (count == block_size && reinterpret_cast<std::uintptr_t>(color_dst) % 16 == 0 &&
        reinterpret_cast<std::uintptr_t>(depth_dst) % 16 == 0) {
        const __m128 far = _mm_set1_ps(1.0f);
        const __m128i fill = _mm_set1_epi32(static_cast<int>(background));
        for (int i = 0; i < block_size; i += 4) {
            const __m128 d = _mm_loadu_ps(depth + i);
            const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(color + i));
            const __m128i drawn = _mm_castps_si128(_mm_cmplt_ps(d, far));
            _mm_stream_si128(reinterpret_cast<__m128i*>(color_dst + i),
                             _mm_or_si128(_mm_and_si128(drawn, c), _mm_andnot_si128(drawn, fill)));
            _mm_stream_ps(depth_dst + i, d);
        }
        return;
    }
#endif
    for (int i = 0; i < count; ++i) {
        color_dst[i] = depth[i] < 1.0f ? color[i] : background;
        depth_dst[i] = depth[i];
    }
}

template <class T>
void stream_fill(T* dst, T value, int count) {
    static_assert(sizeof(T) == 4);
    int i = 0;
#if defined(__SSE2__)
    std::uint32_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    const __m128i v = _mm_set1_epi32(static_cast<int>(bits));
    for (; i < count && reinterpret_cast<std::uintptr_t>(dst + i) % 16 != 0; ++i) dst[i] = value;
    for (; i + 4 <= count; i += 4) _mm_stream_si128(reinterpret_cast<__m128i*>(dst + i), v);
#endif
    for (; i < count; ++i) dst[i] = value;
}

// Non-temporal stores are weakly ordered: fence them before another thread
// (or the caller, after the pool's barrier) reads the framebuffer.
void stream_fence() {
#if defined(__SSE2__)
    _mm_sfence();
#endif
}

}  // namespace

void RenderTarget::resize(int width, int height) {
    blocks_x_ = (width + block_size - 1) / block_size;
    blocks_y_ = (height + block_size - 1) / block_size;
    const std::size_t n = std::size_t(blocks_x_) * blocks_y_ * block_pixels;
    color_.assign(n, 0u);
    depth_.assign(n, 1.0f);
}

void RenderTarget::clear(std::uint32_t rgba, float depth) {
    std::fill(color_.begin(), color_.end(), rgba);
    clear_depth(depth);
}

void RenderTarget::clear_depth(float depth) { std::fill(depth_.begin(), depth_.end(), depth); }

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

void RenderTarget::store(Framebuffer& fb, std::uint32_t background) const {
    for_each_run(fb.width(), fb.height(), [&](std::size_t pixel, std::size_t image, int count) {
        stream_run(fb.color() + image, fb.depth() + image, color_.data() + pixel, depth_.data() + pixel, count,
                   background);
    });
    stream_fence();
}

void RenderTarget::load(const Framebuffer& fb) {
    for_each_run(fb.width(), fb.height(), [&](std::size_t pixel, std::size_t image, int count) {
        std::copy_n(fb.color() + image, count, color_.data() + pixel);
        std::copy_n(fb.depth() + image, count, depth_.data() + pixel);
    });
}

void fill_rect(Framebuffer& fb, int x0, int y0, int x1, int y1, std::uint32_t rgba, float depth) {
    for (int y = y0; y < y1; ++y) {
        const std::size_t row = std::size_t(y) * fb.width() + x0;
        stream_fill(fb.color() + row, rgba, x1 - x0);
        stream_fill(fb.depth() + row, depth, x1 - x0);
    }
    stream_fence();
}

}  // namespace raster::pipeline
