// Stage 3, triangle setup: perspective divide, viewport transform, snapping to
// 8-bit sub-pixel fixed point, facing and zero-area rejection, edge functions
// with the top-left fill rule, and plane equations for depth and for
// perspective-correct barycentrics.
#pragma once

#include <algorithm>
#include <cstdint>

#include "fixed_point.hpp"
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
// functions are positive inside. Three cache lines, aligned: the back end
// reads every set-up triangle from memory another core wrote
// (setup_list.hpp), so each line counts; the first holds what coverage
// needs (edges, bounds, pixel offset).
struct alignas(64) SetupTriangle {
    EdgeFunction edges[3];
    std::int16_t min_x, min_y, max_x, max_y;  // inclusive pixel bounds, inside the image (<= 16384 a side)
    float offset_x, offset_y;                 // 0.5 - x0, 0.5 - y0
    PlaneEquation depth;
    PlaneEquation inv_w;             // 1 / w
    PlaneEquation bary1_w, bary2_w;  // screen barycentrics of v1, v2, over w
    std::uint32_t draw;              // index of the draw it belongs to
    float attributes[attribute_floats];
    // Per edge, the low 8 bits floor dropped from E at pixel (0, 0)
    // (e00 - bias in make_edge, setup.cpp): with them, E at a sample
    // position 1/16 pixel steps away is exact (rasterize_samples.inl).
    std::uint8_t edge_fraction[3];
    // Its extent is below 2^15 sub-pixels (128 pixels) along x and y, so
    // its edge values at the pixels within 8 of its bounds are below 2^24
    // and |a|, |b| below 2^15: the kernel's edges_fit_int32 holds without
    // being checked (rasterize.inl).
    bool small_extent;
};
static_assert(sizeof(SetupTriangle) == 192);

// A surface draw's triangle has this beside its SetupTriangle (in a list of
// the chunk's own, at the same index): each attribute as a0, a1 - a0, a2 - a0
// in the SetupTriangle's corner order, interpolated by its barycentrics.
struct SurfaceSetup {
    float uv[6];        // u, then v
    float color[12];    // r, g, b, a of the vertex colors
    float specular[9];  // Gouraud: the specular part (x, y, z); flat: specular[0..2] the face's
};

// A triangle of a frame with extra outputs (output_planes.hpp) has this
// beside its SetupTriangle (in a list of the chunk's own, at the same
// index), as a surface draw has its SurfaceSetup: the SetupTriangle has one
// spare byte, and Phong fills all its attribute slots, so the triangle id
// and normals cannot live in it without a fourth cache line for every frame.
struct OutputSetup {
    std::uint32_t triangle;  // its index in the mesh
    // Gouraud and Phong: n0, n1 - n0, n2 - n0 in the SetupTriangle's corner
    // order (world space, as ClipVertex::normal); flat: the unit face normal
    // in normal[0..2].
    float normal[9];
};

struct Viewport {
    int width, height;
    // How far past a pixel's center its coverage samples may lie along x or
    // y, in 1/256 pixel: 0 with one sample (at the center), at most half a
    // pixel with more (render_target.hpp, sample_reach), so that setup's
    // bounds hold every pixel with a sample inside.
    std::int32_t sample_reach = 0;
};

// A vertex after the perspective divide and viewport transform.
struct WindowVertex {
    std::int32_t x, y;  // snapped, 1/256 pixel
    float z;            // window depth, clamped to [0, 1]
    float inv_w;
};

// The window position of clip-space point `clip`; false if w <= 0, w or z is
// not finite, or |x| or |y| reaches 2^15 pixels (fixed_point.hpp). A pure
// function of `clip`, so computing it once per mesh vertex (project.hpp)
// gives the very bits setup would compute per corner.
bool to_window(const glm::vec4& clip, const Viewport& viewport, WindowVertex& out);

// Whether setup culls a triangle of doubled window area `area` (negative
// when front-facing, as place_triangle computes it) under `cull`: zero
// area, or facing the culled way. On a scalar or on lanes (simd::vint,
// whose comparisons give a vbool), so that setup, its lanes and the
// batch's reach bound (reach_lanes.inl) decide it the same way.
template <class Area>
auto culled_by_facing(Area area, Cull cull) {
    using Mask = decltype(area < area);
    const Mask not_front = area >= Area(0), not_back = area < Area(1);
    return cull == Cull::back ? not_front : cull == Cull::front ? not_back : Mask(not_front & not_back);
}

// Setup's first half, on window positions alone, so most rejected triangles
// cost no more than this: facing, zero area and the pixel-center bounding
// box. Returns false if culled; else writes out's bounds and returns the
// doubled area, negative when the triangle is front-facing, which
// finish_setup then sets up as (a, c, b) so its edges are positive inside.
// Inline: it runs for every input triangle, most of which it rejects.
inline bool place_triangle(const WindowVertex& a, const WindowVertex& b, const WindowVertex& c,
                           const Viewport& viewport, Cull cull, std::int64_t& area, SetupTriangle& out) {
    // Counter-clockwise in NDC (y up) is clockwise on screen (y down): area < 0.
    area = std::int64_t(b.x - a.x) * (c.y - a.y) - std::int64_t(c.x - a.x) * (b.y - a.y);
    if (culled_by_facing(area, cull)) return false;

    // Bounding box of the pixel centers (256 px + 128) inside the triangle's
    // extent, widened by the samples' reach.
    const std::int32_t near_edge = fixed::half + viewport.sample_reach, far_edge = fixed::half - viewport.sample_reach;
    const auto first_center = [near_edge](std::int32_t v) {
        return std::max<std::int32_t>(0, std::int32_t(fixed::floor_to_pixel(v - near_edge + fixed::one - 1)));
    };
    const auto last_center = [far_edge](std::int32_t v, int size) {
        return std::min<std::int32_t>(size - 1, std::int32_t(fixed::floor_to_pixel(v - far_edge)));
    };
    const std::int32_t x0 = first_center(std::min({a.x, b.x, c.x}));
    const std::int32_t x1 = last_center(std::max({a.x, b.x, c.x}), viewport.width);
    const std::int32_t y0 = first_center(std::min({a.y, b.y, c.y}));
    const std::int32_t y1 = last_center(std::max({a.y, b.y, c.y}), viewport.height);
    if (x0 > x1 || y0 > y1) return false;
    out.min_x = std::int16_t(x0);
    out.min_y = std::int16_t(y0);
    out.max_x = std::int16_t(x1);
    out.max_y = std::int16_t(y1);
    return true;
}

// The attributes of a triangle's corners, in its input order.
struct TriangleSources {
    const ClipVertex* corner[3];
    const VertexSurface* surface[3] = {};  // a surface draw's, else null
};

// Setup's second half for a triangle place_triangle accepted with `area`:
// edge functions, plane equations and attributes. `flat_color` is used with
// flat shading only. With `surface` (a surface draw: sources.surface set)
// the surface attributes go there; with `output` (a frame with extra
// outputs) the normals go there (its triangle id is the caller's).
void finish_setup(const WindowVertex& a, const WindowVertex& b, const WindowVertex& c, const TriangleSources& sources,
                  std::int64_t area, Shading shading, const glm::vec3& flat_color, std::uint32_t draw,
                  SetupTriangle& out, SurfaceSetup* surface = nullptr, OutputSetup* output = nullptr);

// The ClipVertex fields of Gouraud's and Phong's attribute slots, in slot
// order, three floats each as a0, a1 - a0, a2 - a0.
inline constexpr glm::vec3 ClipVertex::*gouraud_attributes[] = {&ClipVertex::color};
inline constexpr glm::vec3 ClipVertex::*phong_attributes[] = {&ClipVertex::world, &ClipVertex::normal};

// finish_setup's surface and output attributes (`surface`, `output` when not
// null), the part the lanes (setup_lanes.hpp) leave to assembly: of
// `sources` wound as the set-up triangle is ((a, c, b) when `front`).
void setup_surface_outputs(const TriangleSources& sources, bool front, Shading shading, SurfaceSetup* surface,
                           OutputSetup* output);

// Sets up triangle (a, b, c) into `out`; returns false if it is culled by
// facing, has zero area, covers no pixel center's bounding box inside the
// image, or has a vertex with w <= 0, non-finite w or non-finite window coordinates.
// `flat_color` is used with flat shading only; `sources`, `surface` and
// `output` as finish_setup's (sources.corner is ignored: a, b, c are the corners).
bool setup_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const Viewport& viewport, Cull cull,
                    Shading shading, const glm::vec3& flat_color, std::uint32_t draw, SetupTriangle& out,
                    const TriangleSources& sources = {}, SurfaceSetup* surface = nullptr,
                    OutputSetup* output = nullptr);

}  // namespace raster::pipeline
