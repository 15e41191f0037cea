// Stage 6 storage: the color and depth buffers the rasterizer writes, kept
// block-linear (8x8 pixel blocks, each 64 contiguous pixels, blocks in
// row-major order) so one block is a few aligned SIMD loads: each plane
// starts on a cache line, so no 64-byte vector straddles two (at AVX-512
// every vector of a 16-byte aligned plane did).
//
// A target covers a rectangle of the image whose top-left pixel is its
// origin. The renderer gives each worker one tile-sized target (64x64, 32 KiB
// of color and depth, so it stays in L1/L2) and moves it from tile to tile:
// its depth cleared when a tile is first drawn in a frame (by the store of
// its previous tile, tile_memory.inl), loaded from the framebuffer when a
// later batch draws the tile again (a block when a triangle first reaches
// it), stored back once the batch's triangles are drawn (the blocks it
// has). Each framebuffer pixel is so written once per batch that touches
// it, with no separate clear or resolve pass over the image.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <span>
#include <vector>

#include "pipeline/uninitialized.hpp"
#include "raster/framebuffer.hpp"
#include "raster/limits.hpp"

namespace raster::pipeline {

inline constexpr int block_size = 8;
inline constexpr int block_pixels = block_size * block_size;
// The depth a frame clears to: the far plane, which no fragment's depth test
// (LESS) passes against 1 unless it is nearer.
inline constexpr float far_depth = 1.0f;

class RenderTarget {
public:
    // Room for width x height pixels (rounded up to whole blocks).
    void resize(int width, int height);
    // Places the target's top-left pixel at image pixel (x, y), both
    // multiples of block_size.
    void place(int x, int y) {
        origin_x_ = x;
        origin_y_ = y;
    }
    void clear(std::uint32_t rgba, float depth);

    int blocks_x() const { return blocks_x_; }
    int blocks_y() const { return blocks_y_; }
    int origin_x() const { return origin_x_; }
    int origin_y() const { return origin_y_; }
    std::size_t pixel_count() const { return color_.size(); }  // whole blocks
    // The block holding image pixel (px, py), which must lie in the target.
    // These and the row accessors below are always inlined: the SIMD
    // backends call them, and a copy compiled for one ISA must not serve
    // the others (tests/check_isa_symbols.cmake).
    [[gnu::always_inline]] std::uint32_t* color_block_at(int px, int py) { return color_.data() + offset(px, py); }
    [[gnu::always_inline]] float* depth_block_at(int px, int py) { return depth_.data() + offset(px, py); }
    // Every block's colors, the block at the origin first (color_block_at
    // is an offset from it).
    std::uint32_t* colors() { return color_.data(); }
    // The target's part of image row py, which must cross the target: its
    // pixel x (from the target's left edge) is at row_pixel(x) from this.
    [[gnu::always_inline]] const std::uint32_t* color_row(int py) const {
        return color_.data() + offset(origin_x_, py) + in_block(py);
    }
    [[gnu::always_inline]] const float* depth_row(int py) const {
        return depth_.data() + offset(origin_x_, py) + in_block(py);
    }
    // Blocks are stored one after another, a block's rows one after another.
    static std::size_t row_pixel(int x) {
        return std::size_t(unsigned(x) / block_size) * block_pixels + unsigned(x) % block_size;
    }

    // Copies the target's pixels that lie in `fb` (the image) into it, before
    // drawing over a part of the image an earlier batch drew. The way back,
    // after drawing, is the backend's store_tile (tile_memory.inl). A target
    // of at most 64 blocks, an even number across (a tile), copies a block
    // only when a triangle first reaches it (load_block), and the store
    // leaves out the blocks none reached: the image holds their pixels.
    void load(const Framebuffer& fb);
    // The blocks load left to copy, bit by * blocks_x + bx; 0 once stored.
    std::uint64_t unloaded_blocks() const { return unloaded_; }
    static int block_bit(int bx, int by, int blocks_x) { return by * blocks_x + bx; }
    // Copies block `bit` (one set in unloaded_blocks) from the image.
    void load_block(int bit);
    // After the store: every block is the target's own again, none composed.
    void forget_unloaded() {
        unloaded_ = 0;
        composed_ = 0;
        reloaded_ = false;
    }

    // A blend draw reads the colors it blends over, so the blocks it reaches
    // must hold their colors outright, not "background where depth is far"
    // (the store's rule, which would also undo a blend over the background,
    // since blending writes no depth). compose_block gives the pixels of the
    // block holding (px, py), and of its horizontal partner (the store's
    // 16-lane vectors span two blocks), whose depth is far the `background`
    // color, unless the tile was reloaded (whose colors are the image's);
    // the store then copies composed blocks' colors as they are. A target
    // of at most 64 blocks, an even number across (a tile).
    void compose_block(int px, int py, std::uint32_t background);
    // The blocks whose colors are explicit, bit by * blocks_x + bx.
    std::uint64_t composed_blocks() const { return reloaded_ ? ~std::uint64_t(0) : composed_; }

private:
    [[gnu::always_inline]] std::size_t offset(int px, int py) const {
        const int bx = (px - origin_x_) / block_size, by = (py - origin_y_) / block_size;
        return (std::size_t(by) * blocks_x_ + bx) * block_pixels;
    }
    static std::size_t in_block(int py) { return std::size_t(unsigned(py) % block_size) * block_size; }
    // Copies `count` pixels of image row run `image` to the target's `pixel`.
    void copy_run(const Framebuffer& fb, std::size_t pixel, std::size_t image, int count);
    // Calls fn(target_pixels, image_offset, count) for each row run of
    // pixels the target shares with a width x height image.
    template <class Fn>
    void for_each_run(int width, int height, Fn&& fn) const;

    int blocks_x_ = 0, blocks_y_ = 0;
    int origin_x_ = 0, origin_y_ = 0;
    std::uint64_t unloaded_ = 0;
    std::uint64_t composed_ = 0;           // compose_block's blocks
    bool reloaded_ = false;                // load() since the last store
    const Framebuffer* source_ = nullptr;  // the image load copies from
    std::vector<std::uint32_t, LineAligned<std::uint32_t>> color_;
    std::vector<float, LineAligned<float>> depth_;
};

// A sample position: 1/16 pixel from the pixel center, x right, y down.
struct SampleOffset {
    int x, y;
};
// The standard positions of Direct3D 11 and Vulkan for `samples`
// (valid_sample_count), in their table's order (docs/scene-format.md,
// "Anti-aliasing"). Constant, so that the kernels' tables of them are
// built at compile time.
namespace sample_table {
inline constexpr SampleOffset one[] = {{0, 0}};
inline constexpr SampleOffset two[] = {{4, 4}, {-4, -4}};
inline constexpr SampleOffset four[] = {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}};
inline constexpr SampleOffset eight[] = {{1, -3}, {-1, 3}, {5, 1}, {-3, -5}, {-5, 5}, {-7, -1}, {3, 7}, {7, -7}};
inline constexpr SampleOffset sixteen[] = {{1, 1},  {-1, -3}, {-3, 2},  {4, -1}, {-5, -2}, {2, 5},  {5, 3}, {3, -5},
                                           {-2, 6}, {0, -7},  {-4, -6}, {-6, 4}, {-8, 0},  {7, -4}, {6, 7}, {-7, -8}};
}  // namespace sample_table
constexpr std::span<const SampleOffset> sample_offsets(int samples) {
    using namespace sample_table;
    switch (samples) {
        case 2: return two;
        case 4: return four;
        case 8: return eight;
        case 16: return sixteen;
        default: return one;
    }
}
// How far from a pixel's center its farthest sample lies along x or y, in
// 1/256 pixel (setup's Viewport::sample_reach): 0 for one sample, at most
// half a pixel.
std::int32_t sample_reach(int samples);

// A tile's part of the SampleBuffer: a square of blocks_side 8x8 blocks
// whose top-left pixel is (origin_x, origin_y), blocks in row-major order.
// Block b holds, from block_at, `samples` planes of 64 depths (pixels in
// the block's row-major order), and in the two color arrays the same places
// hold the sample's linear color as 16-bit unorm: R | G << 16, and B. A
// sample whose depth is still far_depth holds the background (its color is
// not cleared), as in the single-sample target.
//
// A block's samples are cleared when a triangle first reaches it in a frame
// (bit by * blocks_side + bx of `live`, which the frame's first batch at the
// tile starts at 0), and the resolve after a batch reads only the blocks of
// `touched`: those the batch reached, and on the tile's first batch of the
// frame every block, the ones not live resolving to the background. So a
// frame clears and resolves what its triangles reach, not whole tiles, as
// the single-sample target loads and stores only the blocks triangles reach.
struct SampleTile {
    float* depth;
    std::uint32_t* rg;
    std::uint32_t* b;
    int samples;
    int origin_x, origin_y;
    int blocks_side;         // blocks along each side of the tile (at most 8)
    std::uint64_t* live;     // the blocks this frame has cleared
    std::uint64_t* touched;  // the blocks the resolve reads
    // The blocks a blend draw reached this frame (reset with `live`): their
    // samples hold what they show outright, a sample no triangle drew
    // holding background_sample in `b`, not just a far depth, so that a
    // blend, which writes no depth, can tell the background it blended over
    // from one it did not reach. A blended sample's `b` is B | (1 - A) << 16
    // (premultiplied B, 16-bit unorm); an opaque one's (1 - A) is 0.
    std::uint64_t* composed;
    // The index of sample 0 of the first pixel of the block holding image
    // pixel (px, py), which lies in the tile.
    std::size_t block_at(int px, int py) const {
        const int bx = (px - origin_x) / block_size, by = (py - origin_y) / block_size;
        return (std::size_t(by) * std::size_t(blocks_side) + std::size_t(bx)) * std::size_t(samples) * block_pixels;
    }
};

// The `b` word of a composed block's sample that no triangle drew: B 65535
// at alpha 0 (1 - A = 65535), which premultiplied color never is.
inline constexpr std::uint32_t background_sample = 0xffffffffu;

// The per-sample state of a multisampled frame, for the whole image: a tile
// is drawn by one batch after another, and each must find the samples the
// earlier ones left (a resolved 8-bit pixel cannot be split again). Each
// tile's samples are contiguous (SampleTile), so a worker draws a tile in
// place, with no load or store of its own: 12 bytes a sample.
//
// Beside the image's tiles it keeps one per worker, in which a tile is
// drawn when a batch first draws it in the frame: there it stays in the
// worker's cache, where the image's tiles, larger than the caches, were
// read from memory each frame and written back. Its resolve streams the
// samples to the image's tile (resolve_tile), unless the batch is the
// frame's last, so that a later batch finds them; a tile drawn again is
// drawn in place.
class SampleBuffer {
public:
    // Room for `tiles` tiles of tile_side x tile_side pixels (a multiple of
    // block_size) and `workers` scratch tiles at `samples` per pixel, their
    // values indeterminate and no block live: a frame clears the blocks it
    // reaches (SampleTile).
    void resize(int tiles, int workers, int tile_side, int samples);
    static std::uint64_t bytes_needed(int tiles, int workers, int tile_side, int samples) {
        const std::uint64_t count = std::uint64_t(tiles) + std::uint64_t(workers);
        const std::uint64_t n = count * std::uint64_t(tile_side) * std::uint64_t(tile_side) * std::uint64_t(samples);
        return LineAligned<float>::bytes(n) + 2 * LineAligned<std::uint32_t>::bytes(n) +
               2 * count * sizeof(std::uint64_t);
    }
    int samples() const { return samples_; }
    // Tile `index`, whose top-left pixel is image pixel (x, y), with
    // its live mask and `touched`.
    SampleTile tile(int index, int x, int y, std::uint64_t* touched);
    // Worker `worker`'s scratch tile, placed at image pixel (x, y).
    SampleTile scratch(int worker, int x, int y, std::uint64_t* touched) {
        return tile(tiles_ + worker, x, y, touched);
    }

private:
    int samples_ = 1, tile_side_ = 0, tiles_ = 0;
    // Written before they are read: a frame clears the blocks it reaches
    // (SampleTile), so a fresh buffer (100 MB at 1080p and 4 samples) is
    // not written whole and its pages are touched only where a frame keeps
    // a tile's samples.
    UninitializedVector<float> depth_;
    UninitializedVector<std::uint32_t> rg_, b_;
    std::vector<std::uint64_t> live_, composed_;  // per tile
};

// Sets the pixels [x0, x1) x [y0, y1) of `fb` to color `rgba` and `depth`:
// a tile no triangle touched.
void fill_rect(Framebuffer& fb, int x0, int y0, int x1, int y1, std::uint32_t rgba, float depth);

}  // namespace raster::pipeline
