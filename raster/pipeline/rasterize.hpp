// Stages 4b and 5, the back end: z-buffered rasterization and fragment
// shading of one tile. The kernel is written once (rasterize.inl over the
// lane types of math/simd/lanes.hpp, shading in shade.inl) and compiled once
// per ISA in pipeline/isa/; a Backend is one such compilation.
#pragma once

#include <cstdint>
#include <span>

#include "pipeline/lighting.hpp"
#include "pipeline/render_target.hpp"
#include "pipeline/setup.hpp"

namespace raster::pipeline {

// What the fragment stage needs of the draw a triangle came from.
struct DrawRecord {
    ShadeParams shade;
    Shading shading = Shading::phong;
    bool srgb = false;
};

struct TileWork {
    int x0, y0, x1, y1;  // pixel rectangle [x0, x1) x [y0, y1), 8-aligned origin, inside the image
    int width, height;   // image size
    std::span<const std::uint32_t> triangles;  // indices into `setup`, in submission order
    const SetupTriangle* setup;
    const DrawRecord* draws;
    RenderTarget* target;
};

struct Backend {
    const char* name;
    // Rasterizes and shades every triangle of the tile; returns how many
    // fragments passed the depth test.
    std::uint64_t (*rasterize_tile)(const TileWork& work);
};

const Backend& scalar_backend();

// Position of lane k of a block, row-major within the 8x8 block.
struct BlockLanes {
    alignas(64) std::int32_t x[block_pixels];
    alignas(64) std::int32_t y[block_pixels];
};
inline constexpr BlockLanes block_lanes = [] {
    BlockLanes l{};
    for (int k = 0; k < block_pixels; ++k) {
        l.x[k] = k % block_size;
        l.y[k] = k / block_size;
    }
    return l;
}();

}  // namespace raster::pipeline
