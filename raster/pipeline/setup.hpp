// Stage 3, triangle setup: perspective divide, viewport transform, snapping to
// 8-bit sub-pixel fixed point, facing and zero-area rejection, edge functions
// with the top-left fill rule, and plane equations for depth and for
// perspective-correct barycentrics.
#pragma once

#include <cstdint>

#include "pipeline/vertex.hpp"
#include "raster/types.hpp"

namespace raster::pipeline {

// E(px, py) = c + a px + b py for pixel (px, py), in units of 2^-8 pixel^2
// rounded down, with the fill-rule bias folded in: the pixel center is covered
// by the edge iff E >= 0.
struct EdgeFunction {
    std::int32_t a, b;
    std::int64_t c;
};

// value(px, py) = at_v0 + dx * (px + 0.5 - x0) + dy * (py + 0.5 - y0), where
// (x0, y0) is vertex 0's snapped window position. Every backend evaluates it
// with the same float operations, so depth is bit-identical across ISAs.
struct PlaneEquation {
    float at_v0, dx, dy;
};

// Attribute slots of SetupTriangle::attributes, per shading mode:
// flat: color; Gouraud: c0, c1 - c0, c2 - c0; Phong: p0, p1 - p0, p2 - p0,
// n0, n1 - n0, n2 - n0 (world position and normal).
inline constexpr int attribute_floats = 18;

// One triangle ready for the rasterizer, wound so that all three edge
// functions are positive inside.
struct SetupTriangle {
    EdgeFunction edges[3];
    std::int32_t min_x, min_y, max_x, max_y;  // inclusive pixel bounds, inside the image
    float offset_x, offset_y;                  // 0.5 - x0, 0.5 - y0
    PlaneEquation depth;
    PlaneEquation inv_w;                       // 1 / w
    PlaneEquation bary1_w, bary2_w;            // screen barycentrics of v1, v2, over w
    std::uint32_t draw;                        // index of the draw it belongs to
    float attributes[attribute_floats];
};

struct Viewport {
    int width, height;
};

// Sets up triangle (a, b, c) into `out`; returns false if it is culled by
// facing, has zero area, covers no pixel center's bounding box inside the
// image, or has a vertex with w <= 0, non-finite w or non-finite window coordinates.
// `flat_color` is used with flat shading only.
bool setup_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                    const Viewport& viewport, Cull cull, Shading shading,
                    const glm::vec3& flat_color, std::uint32_t draw, SetupTriangle& out);

}  // namespace raster::pipeline
