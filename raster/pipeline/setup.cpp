#include "pipeline/setup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "math/fixed_point.hpp"

namespace raster::pipeline {

namespace {

struct WindowVertex {
    std::int32_t x, y;  // snapped, 1/256 pixel
    float z;            // window depth
    float inv_w;
    const ClipVertex* source;
};

bool to_window(const ClipVertex& v, const Viewport& vp, WindowVertex& out) {
    // An infinite w would divide every coordinate to 0: a finite-looking
    // vertex at the image center (renderer.hpp: non-finite triangles are dropped).
    if (!(v.clip.w > 0.0f && v.clip.w <= std::numeric_limits<float>::max())) return false;
    const float inv_w = 1.0f / v.clip.w;
    const float x = (v.clip.x * inv_w + 1.0f) * 0.5f * static_cast<float>(vp.width);
    const float y = (1.0f - v.clip.y * inv_w) * 0.5f * static_cast<float>(vp.height);
    const float z = v.clip.z * inv_w * 0.5f + 0.5f;
    // The guard band keeps |x|, |y| below 2^15 pixels; this also rejects NaN.
    if (!(std::fabs(x) < fixed::max_coordinate && std::fabs(y) < fixed::max_coordinate && std::isfinite(z)))
        return false;
    out = {fixed::snap(x), fixed::snap(y), std::clamp(z, 0.0f, 1.0f), inv_w, &v};
    return true;
}

// Edge from vi to vj: E(p) = (xj - xi)(py - yi) - (yj - yi)(px - xi), positive
// on the interior side. Top-left rule (y down): a left edge has the interior
// at larger x (a > 0); a top edge is horizontal with the interior below it
// (a == 0, b > 0). Pixel centers exactly on other edges are not covered, so
// E must be > 0 there: subtracting 1 before flooring turns that into >= 0.
EdgeFunction make_edge(const WindowVertex& vi, const WindowVertex& vj) {
    const std::int32_t a = vi.y - vj.y;
    const std::int32_t b = vj.x - vi.x;
    const bool top_left = a > 0 || (a == 0 && b > 0);
    // E at the center of pixel (0, 0), in 1/256 pixel units squared.
    const std::int64_t e00 = std::int64_t(a) * (fixed::half - vi.x) + std::int64_t(b) * (fixed::half - vi.y);
    // E(px, py) = e00 + 256 (a px + b py), so floor(E / 256) steps by a, b per pixel.
    return {a, b, fixed::floor_to_pixel(e00 - (top_left ? 0 : 1))};
}

// Plane through (x_i, y_i, u_i), relative to vertex 0: gradients by Cramer's
// rule over the snapped positions.
PlaneEquation make_plane(const float dx1, const float dy1, const float dx2, const float dy2,
                         const float inv_det, float u0, float u1, float u2) {
    const float du1 = u1 - u0, du2 = u2 - u0;
    return {u0, (du1 * dy2 - du2 * dy1) * inv_det, (du2 * dx1 - du1 * dx2) * inv_det};
}

void store(float* dst, const glm::vec3& v) {
    dst[0] = v.x;
    dst[1] = v.y;
    dst[2] = v.z;
}

}  // namespace

bool setup_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                    const Viewport& viewport, Cull cull, Shading shading,
                    const glm::vec3& flat_color, std::uint32_t draw, SetupTriangle& out) {
    WindowVertex v[3];
    if (!to_window(a, viewport, v[0]) || !to_window(b, viewport, v[1]) || !to_window(c, viewport, v[2]))
        return false;

    const std::int64_t area = std::int64_t(v[1].x - v[0].x) * (v[2].y - v[0].y) -
                              std::int64_t(v[2].x - v[0].x) * (v[1].y - v[0].y);
    // Counter-clockwise in NDC (y up) is clockwise on screen (y down): area < 0.
    const bool front = area < 0;
    if (area == 0 || (cull == Cull::back && !front) || (cull == Cull::front && front)) return false;
    if (front) std::swap(v[1], v[2]);

    // Bounding box of the pixel centers (256 px + 128) inside the triangle's extent.
    const std::int32_t min_x = std::min({v[0].x, v[1].x, v[2].x}), max_x = std::max({v[0].x, v[1].x, v[2].x});
    const std::int32_t min_y = std::min({v[0].y, v[1].y, v[2].y}), max_y = std::max({v[0].y, v[1].y, v[2].y});
    out.min_x = std::max<std::int32_t>(0, static_cast<std::int32_t>(fixed::floor_to_pixel(min_x - fixed::half + fixed::one - 1)));
    out.min_y = std::max<std::int32_t>(0, static_cast<std::int32_t>(fixed::floor_to_pixel(min_y - fixed::half + fixed::one - 1)));
    out.max_x = std::min<std::int32_t>(viewport.width - 1, static_cast<std::int32_t>(fixed::floor_to_pixel(max_x - fixed::half)));
    out.max_y = std::min<std::int32_t>(viewport.height - 1, static_cast<std::int32_t>(fixed::floor_to_pixel(max_y - fixed::half)));
    if (out.min_x > out.max_x || out.min_y > out.max_y) return false;

    for (int k = 0; k < 3; ++k) out.edges[k] = make_edge(v[k], v[(k + 1) % 3]);

    const float x0 = fixed::to_float(v[0].x), y0 = fixed::to_float(v[0].y);
    const float dx1 = fixed::to_float(v[1].x - v[0].x), dy1 = fixed::to_float(v[1].y - v[0].y);
    const float dx2 = fixed::to_float(v[2].x - v[0].x), dy2 = fixed::to_float(v[2].y - v[0].y);
    const float inv_det = static_cast<float>(double(fixed::one) * fixed::one / static_cast<double>(area < 0 ? -area : area));
    out.offset_x = 0.5f - x0;
    out.offset_y = 0.5f - y0;
    out.depth = make_plane(dx1, dy1, dx2, dy2, inv_det, v[0].z, v[1].z, v[2].z);
    out.inv_w = make_plane(dx1, dy1, dx2, dy2, inv_det, v[0].inv_w, v[1].inv_w, v[2].inv_w);
    out.bary1_w = make_plane(dx1, dy1, dx2, dy2, inv_det, 0.0f, v[1].inv_w, 0.0f);
    out.bary2_w = make_plane(dx1, dy1, dx2, dy2, inv_det, 0.0f, 0.0f, v[2].inv_w);
    out.draw = draw;

    const ClipVertex& s0 = *v[0].source;
    const ClipVertex& s1 = *v[1].source;
    const ClipVertex& s2 = *v[2].source;
    switch (shading) {
        case Shading::flat:
            store(out.attributes, flat_color);
            break;
        case Shading::gouraud:
            store(out.attributes, s0.color);
            store(out.attributes + 3, s1.color - s0.color);
            store(out.attributes + 6, s2.color - s0.color);
            break;
        case Shading::phong:
            store(out.attributes, s0.world);
            store(out.attributes + 3, s1.world - s0.world);
            store(out.attributes + 6, s2.world - s0.world);
            store(out.attributes + 9, s0.normal);
            store(out.attributes + 12, s1.normal - s0.normal);
            store(out.attributes + 15, s2.normal - s0.normal);
            break;
    }
    return true;
}

}  // namespace raster::pipeline
