#include "pipeline/setup.hpp"

#include <cmath>
#include <limits>
#include <span>

#include <glm/geometric.hpp>

#include "fixed_point.hpp"

namespace raster::pipeline {

namespace {

// Edge from vi to vj: E(p) = (xj - xi)(py - yi) - (yj - yi)(px - xi), positive
// on the interior side. Top-left rule (y down): a left edge has the interior
// at larger x (a > 0); a top edge is horizontal with the interior below it
// (a == 0, b > 0). Pixel centers exactly on other edges are not covered, so
// E must be > 0 there: subtracting 1 before flooring turns that into >= 0.
EdgeFunction make_edge(const WindowVertex& vi, const WindowVertex& vj, std::uint8_t& fraction) {
    const std::int32_t a = vi.y - vj.y;
    const std::int32_t b = vj.x - vi.x;
    const bool top_left = a > 0 || (a == 0 && b > 0);
    // E at the center of pixel (0, 0), in 1/256 pixel units squared.
    const std::int64_t e00 = std::int64_t(a) * (fixed::half - vi.x) + std::int64_t(b) * (fixed::half - vi.y);
    // E(px, py) = e00 + 256 (a px + b py), so floor(E / 256) steps by a, b per pixel.
    const std::int64_t biased = e00 - (top_left ? 0 : 1);
    fraction = std::uint8_t(biased & (fixed::one - 1));
    return {a, b, fixed::floor_to_pixel(biased)};
}

// Plane through (x_i, y_i, u_i), relative to vertex 0: gradients by Cramer's
// rule over the snapped positions.
PlaneEquation make_plane(const float dx1, const float dy1, const float dx2, const float dy2, const float inv_det,
                         float u0, float u1, float u2) {
    const float du1 = u1 - u0, du2 = u2 - u0;
    return {u0, (du1 * dy2 - du2 * dy1) * inv_det, (du2 * dx1 - du1 * dx2) * inv_det};
}

void store(float* dst, const glm::vec3& v) {
    dst[0] = v.x;
    dst[1] = v.y;
    dst[2] = v.z;
}

}  // namespace

bool to_window(const glm::vec4& clip, const Viewport& vp, WindowVertex& out) {
    // An infinite w would divide every coordinate to 0: a finite-looking
    // vertex at the image center (renderer.hpp: non-finite triangles are dropped).
    if (!(clip.w > 0.0f && clip.w <= std::numeric_limits<float>::max())) return false;
    const float inv_w = 1.0f / clip.w;
    const float x = (clip.x * inv_w + 1.0f) * 0.5f * static_cast<float>(vp.width);
    const float y = (1.0f - clip.y * inv_w) * 0.5f * static_cast<float>(vp.height);
    const float z = clip.z * inv_w * 0.5f + 0.5f;
    // The guard band keeps |x|, |y| below 2^15 pixels; this also rejects NaN.
    if (!(std::fabs(x) < fixed::max_coordinate && std::fabs(y) < fixed::max_coordinate && std::isfinite(z)))
        return false;
    out = {fixed::snap(x), fixed::snap(y), std::clamp(z, 0.0f, 1.0f), inv_w};
    return true;
}

void finish_setup(const WindowVertex& a, const WindowVertex& b, const WindowVertex& c, const TriangleSources& sources,
                  std::int64_t area, Shading shading, const glm::vec3& flat_color, std::uint32_t draw,
                  SetupTriangle& out, SurfaceSetup* surface, OutputSetup* output) {
    // Front-facing triangles are wound clockwise on screen: swapping v1 and
    // v2 makes every edge function positive inside.
    const bool front = area < 0;
    const WindowVertex v[3] = {a, front ? c : b, front ? b : c};
    for (int k = 0; k < 3; ++k) out.edges[k] = make_edge(v[k], v[(k + 1) % 3], out.edge_fraction[k]);
    const auto below_2_15 = [](std::int32_t p, std::int32_t q, std::int32_t r) {
        return std::max({p, q, r}) - std::min({p, q, r}) < (1 << 15);
    };
    out.small_extent = below_2_15(a.x, b.x, c.x) && below_2_15(a.y, b.y, c.y);

    const float x0 = fixed::to_float(v[0].x), y0 = fixed::to_float(v[0].y);
    const float dx1 = fixed::to_float(v[1].x - v[0].x), dy1 = fixed::to_float(v[1].y - v[0].y);
    const float dx2 = fixed::to_float(v[2].x - v[0].x), dy2 = fixed::to_float(v[2].y - v[0].y);
    const float inv_det =
        static_cast<float>(double(fixed::one) * fixed::one / static_cast<double>(front ? -area : area));
    out.offset_x = 0.5f - x0;
    out.offset_y = 0.5f - y0;
    out.depth = make_plane(dx1, dy1, dx2, dy2, inv_det, v[0].z, v[1].z, v[2].z);
    out.inv_w = make_plane(dx1, dy1, dx2, dy2, inv_det, v[0].inv_w, v[1].inv_w, v[2].inv_w);
    out.bary1_w = make_plane(dx1, dy1, dx2, dy2, inv_det, 0.0f, v[1].inv_w, 0.0f);
    out.bary2_w = make_plane(dx1, dy1, dx2, dy2, inv_det, 0.0f, 0.0f, v[2].inv_w);
    out.draw = draw;

    const ClipVertex& s0 = *sources.corner[0];
    const ClipVertex& s1 = *sources.corner[front ? 2 : 1];
    const ClipVertex& s2 = *sources.corner[front ? 1 : 2];
    const auto attributes = [&](std::span<glm::vec3 ClipVertex::*const> fields) {
        for (std::size_t f = 0; f < fields.size(); ++f) {
            const glm::vec3 ClipVertex::*field = fields[f];
            store(out.attributes + 9 * f, s0.*field);
            store(out.attributes + 9 * f + 3, s1.*field - s0.*field);
            store(out.attributes + 9 * f + 6, s2.*field - s0.*field);
        }
    };
    switch (shading) {
        case Shading::flat: store(out.attributes, flat_color); break;
        case Shading::gouraud: attributes(gouraud_attributes); break;
        case Shading::phong: attributes(phong_attributes); break;
    }
    setup_surface_outputs(sources, front, shading, surface, output);
}

void setup_surface_outputs(const TriangleSources& sources, bool front, Shading shading, SurfaceSetup* surface,
                           OutputSetup* output) {
    const ClipVertex& s0 = *sources.corner[0];
    const ClipVertex& s1 = *sources.corner[front ? 2 : 1];
    const ClipVertex& s2 = *sources.corner[front ? 1 : 2];
    if (output != nullptr) {
        if (shading == Shading::flat) {
            // The face normal flat shading lights with (assemble.cpp), from the corners in their input order.
            const ClipVertex& c0 = *sources.corner[0];
            store(output->normal,
                  glm::normalize(glm::cross(sources.corner[1]->world - c0.world, sources.corner[2]->world - c0.world)));
        } else {
            store(output->normal, s0.normal);
            store(output->normal + 3, s1.normal - s0.normal);
            store(output->normal + 6, s2.normal - s0.normal);
        }
    }
    if (surface != nullptr) {
        const VertexSurface& u0 = *sources.surface[0];
        const VertexSurface& u1 = *sources.surface[front ? 2 : 1];
        const VertexSurface& u2 = *sources.surface[front ? 1 : 2];
        for (int k = 0; k < 2; ++k) {
            surface->uv[3 * k] = u0.uv[k];
            surface->uv[3 * k + 1] = u1.uv[k] - u0.uv[k];
            surface->uv[3 * k + 2] = u2.uv[k] - u0.uv[k];
        }
        for (int k = 0; k < 4; ++k) {
            surface->color[3 * k] = u0.color[k];
            surface->color[3 * k + 1] = u1.color[k] - u0.color[k];
            surface->color[3 * k + 2] = u2.color[k] - u0.color[k];
        }
        if (shading == Shading::gouraud) {
            store(surface->specular, u0.specular);
            store(surface->specular + 3, u1.specular - u0.specular);
            store(surface->specular + 6, u2.specular - u0.specular);
        }
    }
}

bool setup_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const Viewport& viewport, Cull cull,
                    Shading shading, const glm::vec3& flat_color, std::uint32_t draw, SetupTriangle& out,
                    const TriangleSources& sources, SurfaceSetup* surface, OutputSetup* output) {
    WindowVertex v[3];
    if (!to_window(a.clip, viewport, v[0]) || !to_window(b.clip, viewport, v[1]) || !to_window(c.clip, viewport, v[2]))
        return false;
    std::int64_t area = 0;
    if (!place_triangle(v[0], v[1], v[2], viewport, cull, area, out)) return false;
    const TriangleSources corners{{&a, &b, &c}, {sources.surface[0], sources.surface[1], sources.surface[2]}};
    finish_setup(v[0], v[1], v[2], corners, area, shading, flat_color, draw, out, surface, output);
    return true;
}

}  // namespace raster::pipeline
