// Stage 2, clipping in homogeneous clip space (Sutherland-Hodgman against
// planes dot(plane, v) >= 0).
//
// The near (z >= -w) and far (z <= w) planes always clip: after them
// 0 <= w for every vertex and depth stays in [0, 1]. The four side planes are
// a guard band, |x| <= g_x w and |y| <= g_y w with g chosen so that window
// coordinates stay within +-16384 pixels of the image center (below 2^15 in
// magnitude, what the fixed-point setup needs); only triangles that reach past
// it are cut. Everything between the viewport and the guard band is left to
// the rasterizer's scissor, which is exact and cheaper than cutting.
#pragma once

#include <array>
#include <cstdint>

#include "pipeline/vertex.hpp"

namespace raster::pipeline {

// 3 vertices plus at most one more per plane (6 planes).
inline constexpr int max_clipped_vertices = 9;

struct ClipPolygon {
    std::array<ClipVertex, max_clipped_vertices> vertices;
    std::array<VertexSurface, max_clipped_vertices> surface;  // clipped along with them for a surface draw
    int count = 0;
};

struct GuardBand {
    float x = 1.0f, y = 1.0f;  // g_x, g_y as multiples of w

    GuardBand(int width, int height);
};

enum class ClipResult : std::uint8_t {
    inside,   // no plane cuts the triangle: use it as it is
    outside,  // entirely outside the view frustum (or the guard band): drop
    clipped,  // `polygon` holds the clipped polygon, possibly empty
};

// Which planes a clip-space point is outside of: bits 0-5 the clipping planes
// (near, far, guard band), bits 6-9 the frustum sides. A pure function of the
// point, so it can be computed once per mesh vertex (project.hpp).
std::uint32_t outcode(const glm::vec4& clip, const GuardBand& guard);

// The outcode bits of the planes that clip (near, far, guard band).
inline constexpr std::uint32_t outcode_clip_bits = 0x3f;

// Classifies a triangle by its corners' outcodes, as clip_triangle does.
inline ClipResult classify(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (a & b & c) return ClipResult::outside;
    return ((a | b | c) & outcode_clip_bits) ? ClipResult::clipped : ClipResult::inside;
}

// Clips a triangle that classify() reported as clipped into `polygon`;
// with `surface` (a surface draw's corners, in the order a, b, c) their
// VertexSurface too, into polygon.surface.
void clip_polygon(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, std::uint32_t code_a,
                  std::uint32_t code_b, std::uint32_t code_c, const GuardBand& guard, ClipPolygon& polygon,
                  const VertexSurface* const* surface = nullptr);

// Classifies a triangle and, when a plane cuts it, clips it into `polygon`.
// A triangle entirely outside one frustum side plane (|x| > w, not just the
// guard band) is reported as outside as well.
ClipResult clip_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const GuardBand& guard,
                         ClipPolygon& polygon);

}  // namespace raster::pipeline
