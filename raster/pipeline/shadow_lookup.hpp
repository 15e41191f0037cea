// What the lighting equation needs of one light's shadow map
// (shadow_map.hpp draws it; lighting.hpp's shadow_visibility reads it).
#pragma once

#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>

namespace raster::pipeline {

// A light's frame and projection (docs/scene-format.md, "Shadows") and its
// map. Light-space X, Y, Z of a point p are (p - origin) . x, . y and
// -(p - origin) . z; s = (1 + X * scale / q) N / 2 and t = (1 - Y * scale / q) N / 2
// with q = Z for a spot (perspective) and 1 for a directional light, where
// scale is 1 / tan(h) or 1 / r.
struct ShadowLookup {
    glm::vec3 origin{0.0f};
    glm::vec3 x{1.0f, 0.0f, 0.0f}, y{0.0f, 1.0f, 0.0f}, z{0.0f, 0.0f, 1.0f};
    bool perspective = false;
    float scale = 1.0f;
    float near = 0.0f, far = 1.0f;
    int resolution = 1;  // N
    int stride = 1;      // floats from one map row to the next (shadow_texel)
    float bias = 0.0f;
    int pcf = 1;
    const float* texels = nullptr;  // texel (0, 0) of the map, shadow_texel() layout
    // The least and greatest texel of each shadow_summary_tile square of
    // the map, row-major, shadow_summary_columns(N) a row: tile (a, b)'s
    // are summary[2 (b columns + a)] and the float after it.
    const float* summary = nullptr;
};

// The map is row-major with a border of this many texels on every side
// that repeats the nearest edge texel, so the widest PCF window (5 x 5)
// reads the contract's clamped texels without clamping its indices. Each
// row also runs on past the right border far enough for a load of
// shadow_span texels from any column of the map (shadow_visibility).
inline constexpr int shadow_border = 2;
inline constexpr int shadow_span = 32;

// Floats of a map row before its texel 0: the left border and padding up to
// a cache line, so that texel 0 of every row starts a 64-byte line and the
// pass writes its tiles' rows in whole lines (depth_tile_memory.inl).
inline constexpr int shadow_row_start = 16;
static_assert(shadow_row_start >= shadow_border);

// Floats from one row of an N x N map to the next: the row's start, N
// texels, the right border and the slack after it (above),
// rounded up to a whole number of 64-byte cache lines.
inline int shadow_stride(int resolution) { return (shadow_row_start + resolution + shadow_span - 1 + 15) / 16 * 16; }

// The side of a square of texels whose least and greatest values the
// summary keeps (ShadowLookup::summary); the squares on the right and
// bottom edges hold what is left of the map (N need not be a multiple).
// Where every texel of the squares a lookup's windows reach (clamped to
// the map, which is what the border repeats) is at least a lane's
// reference, or none is, the lane's count is known without its texels.
inline constexpr int shadow_summary_tile = 8;
inline int shadow_summary_columns(int resolution) {
    return (resolution + shadow_summary_tile - 1) / shadow_summary_tile;
}

// Where texel (i, j), -shadow_border <= i, j < N + shadow_border, is
// stored relative to texel (0, 0) (ShadowLookup::texels).
inline std::ptrdiff_t shadow_texel(int i, int j, int stride) { return std::ptrdiff_t(j) * stride + i; }

}  // namespace raster::pipeline
