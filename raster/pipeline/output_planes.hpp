// The extra outputs' storage (raster/framebuffer.hpp, FrameOutputs):
// image-sized buffers, row-major as FrameOutputs shows them, that the color
// pass writes beside the tile target, so a frame's outputs need no pass of
// their own: a tile's pixels are cleared to the background when a batch
// first draws the tile in the frame (in cache, just before its triangles
// write them), those of the tiles no batch drew at the frame's end. A
// tile's pixels are written only by the worker drawing the tile.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pipeline/render_target.hpp"
#include "pipeline/thread_pool.hpp"
#include "raster/framebuffer.hpp"

namespace raster::pipeline {

// What the kernel writes (rasterize.hpp, TileWork::outputs), row-major,
// `width` pixels a row: a null buffer is not asked for. The center depth,
// which the kernel also reads, is block-linear as the tile target (8x8
// blocks of 64 pixels, `blocks_x` a row), so that its loads stay inside
// the tile; it is copied out row-major at the frame's end when it is the
// depth output.
struct OutputPlanes {
    float* center_depth = nullptr;  // multisampled frames: the pixel centers' own z-buffer
    float* normal = nullptr;        // x, y, z per pixel
    std::uint32_t* object_id = nullptr;
    std::uint32_t* triangle_id = nullptr;
    int width = 0;
    int blocks_x = 0;

    // The first center depth of the block holding image pixel (px, py).
    std::size_t center_block(int px, int py) const {
        return (std::size_t(py / block_size) * std::size_t(blocks_x) + std::size_t(px / block_size)) * block_pixels;
    }
    // The frame needs each triangle's OutputSetup (triangle ids or normals).
    bool per_triangle() const { return normal != nullptr || triangle_id != nullptr; }
};

class OutputBuffer {
public:
    // Bytes begin() allocates for `request` (none when it asks for nothing).
    static std::uint64_t bytes_needed(int width, int height, int samples, const OutputRequest& request);

    // Sizes the buffers for a frame asking for `request` (kept allocated
    // while later frames ask for the same ones); their values are set by
    // clear() before the frame draws there.
    void begin(int width, int height, int samples, const OutputRequest& request);
    const OutputRequest& request() const { return request_; }
    const OutputPlanes& planes() const { return planes_; }
    // Sets pixels [x0, x1) x [y0, y1) to the background: ids to 0 and
    // no_triangle, normals to 0, center depth to far_depth.
    void clear(int x0, int y0, int x1, int y1);
    // Makes view() show the frame's buffers: depth from `fb` at one sample
    // (its z-buffer, which the frame kept), the center depth copied out
    // when multisampled.
    void finish(const Framebuffer& fb, ThreadPool& pool);
    const FrameOutputs& view() const { return view_; }

private:
    OutputRequest request_{};
    int width_ = 0, height_ = 0, samples_ = 1;
    std::vector<float, LineAligned<float>> center_depth_;
    std::vector<float, LineAligned<float>> normal_, depth_;  // depth_: the center depth row-major
    std::vector<std::uint32_t, LineAligned<std::uint32_t>> object_id_, triangle_id_;
    OutputPlanes planes_{};
    FrameOutputs view_{};
};

}  // namespace raster::pipeline
