#include "pipeline/output_planes.hpp"

#include <algorithm>
#include <cstring>

namespace raster::pipeline {

namespace {

// Resized, not assigned: the values are set by a parallel pass after it.
template <class Plane>
void size_plane(Plane& plane, bool asked, std::size_t n) {
    plane.resize(asked ? n : 0);
    if (!asked) plane.shrink_to_fit();
}

std::size_t blocks_along(int pixels) { return (std::size_t(pixels) + block_size - 1) / block_size; }

// Block rows per clearing or copying work item.
constexpr std::size_t rows_per_item = 4;

}  // namespace

std::uint64_t OutputBuffer::bytes_needed(int width, int height, int samples, const OutputRequest& request) {
    const std::uint64_t padded = blocks_along(width) * blocks_along(height) * block_pixels;
    const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
    std::uint64_t bytes = 0;
    if (request.depth) bytes += 4 * pixels;
    if (request.any() && samples > 1) bytes += 4 * padded;
    if (request.normal) bytes += 12 * (padded + pixels);
    if (request.object_id) bytes += 4 * (padded + pixels);
    if (request.triangle_id) bytes += 4 * (padded + pixels);
    return bytes;
}

void OutputBuffer::begin(int width, int height, int samples, const OutputRequest& request, ThreadPool& pool) {
    request_ = request;
    width_ = width;
    height_ = height;
    samples_ = samples;
    const std::size_t blocks_x = blocks_along(width), blocks_y = blocks_along(height);
    const std::size_t padded = blocks_x * blocks_y * block_pixels;
    size_plane(center_depth_, request.any() && samples > 1, padded);
    size_plane(normal_, request.normal, 3 * padded);
    size_plane(object_id_, request.object_id, padded);
    size_plane(triangle_id_, request.triangle_id, padded);
    const auto data = [](auto& plane) { return plane.empty() ? nullptr : plane.data(); };
    planes_ = {data(center_depth_), data(normal_), data(object_id_), data(triangle_id_), int(blocks_x)};
    if (!request.any()) return;
    const std::size_t row = blocks_x * block_pixels;
    pool.parallel_for((blocks_y + rows_per_item - 1) / rows_per_item, [&](std::size_t item, int) {
        const std::size_t first = item * rows_per_item * row, last = std::min(blocks_y, (item + 1) * rows_per_item) * row;
        if (planes_.center_depth) std::fill(planes_.center_depth + first, planes_.center_depth + last, far_depth);
        if (planes_.normal) std::fill(planes_.normal + 3 * first, planes_.normal + 3 * last, 0.0f);
        if (planes_.object_id) std::fill(planes_.object_id + first, planes_.object_id + last, 0u);
        if (planes_.triangle_id) std::fill(planes_.triangle_id + first, planes_.triangle_id + last, no_triangle);
    });
}

void OutputBuffer::finish(const Framebuffer& fb, ThreadPool& pool) {
    if (!request_.any()) {
        view_ = {};
        return;
    }
    const std::size_t width = std::size_t(width_), height = std::size_t(height_);
    // Sized here, not in begin(): the last frame's view stays valid until now.
    size_plane(depth_out_, request_.depth, width * height);
    size_plane(normal_out_, request_.normal, 3 * width * height);
    size_plane(object_id_out_, request_.object_id, width * height);
    size_plane(triangle_id_out_, request_.triangle_id, width * height);
    pool.parallel_for((height + rows_per_item - 1) / rows_per_item, [&](std::size_t item, int) {
        for (std::size_t y = item * rows_per_item; y < std::min(height, (item + 1) * rows_per_item); ++y) {
            const std::size_t out = y * width;
            if (request_.depth && samples_ == 1) std::memcpy(&depth_out_[out], fb.depth() + out, width * sizeof(float));
            for (std::size_t x = 0; x < width; ++x) {
                const std::size_t b = planes_.block(int(x), int(y));
                const std::size_t at = b * block_pixels + (y % block_size) * block_size + x % block_size;
                if (request_.depth && samples_ > 1) depth_out_[out + x] = planes_.center_depth[at];
                if (planes_.object_id) object_id_out_[out + x] = planes_.object_id[at];
                if (planes_.triangle_id) triangle_id_out_[out + x] = planes_.triangle_id[at];
                if (planes_.normal) {
                    const std::size_t n = at + 2 * b * block_pixels;  // 3 b * 64 + (at - 64 b)
                    for (std::size_t c = 0; c < 3; ++c)
                        normal_out_[3 * (out + x) + c] = planes_.normal[n + c * block_pixels];
                }
            }
        }
    });
    view_ = {width_, height_, depth_out_, normal_out_, object_id_out_, triangle_id_out_};
}

}  // namespace raster::pipeline
