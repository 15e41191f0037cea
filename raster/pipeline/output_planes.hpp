// The extra outputs' storage (raster/framebuffer.hpp, FrameOutputs): planes
// over the whole image that the color pass writes beside the tile target,
// block-linear as the target is (8x8 blocks of 64 contiguous pixels, blocks
// in row-major order), so a lane group's values are one masked vector store
// whatever the ISA. A tile's blocks are written only by the worker drawing
// the tile, so no two threads share a block. At the frame's end they are
// copied into row-major buffers, which FrameOutputs shows.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pipeline/render_target.hpp"
#include "pipeline/thread_pool.hpp"
#include "raster/framebuffer.hpp"

namespace raster::pipeline {

// What the kernel writes (rasterize.hpp, TileWork::outputs): a null plane
// is not asked for.
struct OutputPlanes {
    float* center_depth = nullptr;  // multisampled frames: the pixel centers' own z-buffer
    float* normal = nullptr;        // block b: x at 192 b, y at 192 b + 64, z at 192 b + 128
    std::uint32_t* object_id = nullptr;
    std::uint32_t* triangle_id = nullptr;
    int blocks_x = 0;

    // The index of the block holding image pixel (px, py).
    std::size_t block(int px, int py) const {
        return std::size_t(py / block_size) * std::size_t(blocks_x) + std::size_t(px / block_size);
    }
};

class OutputBuffer {
public:
    // Bytes configure() allocates for `request` (none when it asks for nothing).
    static std::uint64_t bytes_needed(int width, int height, int samples, const OutputRequest& request);

    // Sizes the planes for a frame asking for `request` (kept allocated
    // while a later frame asks for the same ones) and clears them: ids to
    // the background, normals to 0, center depth to far_depth.
    void begin(int width, int height, int samples, const OutputRequest& request, ThreadPool& pool);
    const OutputRequest& request() const { return request_; }
    const OutputPlanes& planes() const { return planes_; }
    // Copies the planes into the row-major buffers, depth from `fb` at one
    // sample (its depth, which the frame kept) and from the center depth
    // when multisampled.
    void finish(const Framebuffer& fb, ThreadPool& pool);
    const FrameOutputs& view() const { return view_; }

private:
    template <class T>
    using Plane = std::vector<T, LineAligned<T>>;

    OutputRequest request_{};
    int width_ = 0, height_ = 0, samples_ = 1;
    Plane<float> center_depth_, normal_;
    Plane<std::uint32_t> object_id_, triangle_id_;
    OutputPlanes planes_{};
    std::vector<float> depth_out_, normal_out_;
    std::vector<std::uint32_t> object_id_out_, triangle_id_out_;
    FrameOutputs view_{};
};

}  // namespace raster::pipeline
