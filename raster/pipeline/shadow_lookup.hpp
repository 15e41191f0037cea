// What the lighting equation needs of one light's shadow map
// (shadow_map.hpp draws it; lighting.hpp's shadow_visibility reads it).
#pragma once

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
    int blocks_x = 1;    // 8x8 blocks per map row (shadow_texel)
    float bias = 0.0f;
    int pcf = 1;
    const float* texels = nullptr;  // the map, shadow_texel() layout
};

// Where texel (i, j) of a map with `blocks_x` blocks a row is stored.
inline std::uint32_t shadow_texel(std::uint32_t i, std::uint32_t j, std::uint32_t blocks_x) {
    return ((j >> 3) * blocks_x + (i >> 3)) * 64 + (j & 7) * 8 + (i & 7);
}

}  // namespace raster::pipeline
