#include "pipeline/output_planes.hpp"

#include <algorithm>

namespace raster::pipeline {

namespace {

template <class Plane>
void size_plane(Plane& plane, bool asked, std::size_t n) {
    plane.resize(asked ? n : 0);
    if (!asked) plane.shrink_to_fit();
}

}  // namespace

std::uint64_t OutputBuffer::bytes_needed(int width, int height, int samples, const OutputRequest& request) {
    const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
    std::uint64_t bytes = 0;
    const std::uint64_t blocks =
        std::uint64_t((width + block_size - 1) / block_size) * std::uint64_t((height + block_size - 1) / block_size);
    // Each plane as LineAligned allocates it (from 2 MiB on, in huge pages).
    if (request.any() && samples > 1)
        bytes +=
            LineAligned<float>::bytes(blocks * block_pixels) + (request.depth ? LineAligned<float>::bytes(pixels) : 0);
    if (request.normal) bytes += LineAligned<float>::bytes(3 * pixels);
    if (request.object_id) bytes += LineAligned<std::uint32_t>::bytes(pixels);
    if (request.triangle_id) bytes += LineAligned<std::uint32_t>::bytes(pixels);
    return bytes;
}

void OutputBuffer::begin(int width, int height, int samples, const OutputRequest& request) {
    request_ = request;
    width_ = width;
    height_ = height;
    samples_ = samples;
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    const int blocks_x = (width + block_size - 1) / block_size, blocks_y = (height + block_size - 1) / block_size;
    size_plane(center_depth_, request.any() && samples > 1,
               std::size_t(blocks_x) * std::size_t(blocks_y) * block_pixels);
    size_plane(normal_, request.normal, 3 * pixels);
    size_plane(object_id_, request.object_id, pixels);
    size_plane(triangle_id_, request.triangle_id, pixels);
    const auto data = [](auto& plane) { return plane.empty() ? nullptr : plane.data(); };
    planes_ = {data(center_depth_), data(normal_), data(object_id_), data(triangle_id_), width, blocks_x};
}

void OutputBuffer::clear(int x0, int y0, int x1, int y1) {
    const std::size_t count = std::size_t(x1 - x0);
    if (planes_.center_depth) {
        // Whole blocks: a tile's, whose origin is a multiple of block_size.
        const std::size_t run = std::size_t((x1 - x0 + block_size - 1) / block_size) * block_pixels;
        for (int y = y0; y < y1; y += block_size)
            std::fill_n(planes_.center_depth + planes_.center_block(x0, y), run, far_depth);
    }
    for (int y = y0; y < y1; ++y) {
        const std::size_t at = std::size_t(y) * std::size_t(width_) + std::size_t(x0);
        if (planes_.normal) std::fill_n(planes_.normal + 3 * at, 3 * count, 0.0f);
        if (planes_.object_id) std::fill_n(planes_.object_id + at, count, 0u);
        if (planes_.triangle_id) std::fill_n(planes_.triangle_id + at, count, no_triangle);
    }
}

void OutputBuffer::finish(const Framebuffer& fb, ThreadPool& pool) {
    if (!request_.any()) {
        view_ = {};
        return;
    }
    const std::size_t pixels = std::size_t(width_) * std::size_t(height_);
    std::span<const float> depth;
    if (request_.depth && samples_ == 1) depth = std::span(fb.depth(), pixels);
    if (request_.depth && samples_ > 1) {
        depth_.resize(pixels);
        pool.parallel_for(std::size_t(height_), [&](std::size_t y, int) {
            for (int x = 0; x < width_; ++x)
                depth_[y * std::size_t(width_) + std::size_t(x)] =
                    planes_.center_depth[planes_.center_block(x, int(y)) + y % block_size * block_size +
                                         std::size_t(x % block_size)];
        });
        depth = depth_;
    }
    view_ = {width_, height_, depth, normal_, object_id_, triangle_id_};
}

}  // namespace raster::pipeline
