// The sizes the renderer and the scene format accept, defined once here
// (raster/renderer.hpp, Conventions, Limits, says what each protects).
#pragma once

#include <cstddef>

namespace raster {

// Largest image side, width and height alike: a Renderer's size and a scene
// file's `image` block are 1 to max_image_side pixels a side.
inline constexpr int max_image_side = 16384;

// Largest shadow map side (ShadowMapping::resolution): a 16384^2 map of
// floats is 1 GiB, which begin_frame also checks against the memory the
// process may use.
inline constexpr int max_shadow_resolution = 16384;

// Per draw: the transformed vertices take 52 bytes each, so at most 3.25 GiB;
// 3 * max_draw_triangles indices fit 32 bits with room to spare.
inline constexpr std::size_t max_draw_vertices = std::size_t(1) << 26;
inline constexpr std::size_t max_draw_triangles = std::size_t(1) << 28;

// Samples per pixel (RendererConfig::samples, a scene's render.samples):
// 1, 2, 4, 8 or 16, the counts whose standard positions the scene format
// lists.
inline constexpr int max_samples = 16;
constexpr bool valid_sample_count(int n) { return n == 1 || n == 2 || n == 4 || n == 8 || n == 16; }

}  // namespace raster
