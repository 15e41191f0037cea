#include "pipeline/assemble.hpp"

#include <cmath>

#include <glm/geometric.hpp>

namespace raster::pipeline {

namespace {

// The geometric normal from world-space positions: counter-clockwise
// vertices (right-handed) face the viewer.
glm::vec3 face_normal(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
    return glm::normalize(glm::cross(b.world - a.world, c.world - a.world));
}

bool finite(const glm::vec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

void emit(const DrawContext& d, const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
          const glm::vec3& flat_color, std::vector<SetupTriangle>& out, FrameStats& stats) {
    SetupTriangle& t = out.emplace_back();
    if (!setup_triangle(a, b, c, d.viewport, d.options.cull, d.options.shading, flat_color, d.draw, t)) {
        out.pop_back();
        ++stats.triangles_culled;
        return;
    }
    ++stats.triangles_drawn;
}

}  // namespace

void assemble_triangles(const DrawContext& d, std::size_t first, std::size_t last,
                        std::vector<SetupTriangle>& out, FrameStats& stats) {
    const std::vector<std::uint32_t>& indices = d.mesh->indices;
    const ShadeParams& shade = *d.shade;
    const Shading shading = d.options.shading;
    const bool has_normals = !d.mesh->normals.empty();
    const bool flat = shading == Shading::flat;
    ClipPolygon polygon;
    for (std::size_t i = first * 3; i < last * 3; i += 3) {
        ++stats.triangles_in;
        ClipVertex a = d.vertices[indices[i]];
        ClipVertex b = d.vertices[indices[i + 1]];
        ClipVertex c = d.vertices[indices[i + 2]];
        if (!finite(a.clip) || !finite(b.clip) || !finite(c.clip)) {
            ++stats.triangles_culled;
            continue;
        }
        if (!has_normals && !flat) {
            // No vertex normals: every corner takes the face normal.
            a.normal = b.normal = c.normal = face_normal(a, b, c);
            if (shading == Shading::gouraud) {
                a.color = light_point(shade, a.world, a.normal);
                b.color = light_point(shade, b.world, b.normal);
                c.color = light_point(shade, c.world, c.normal);
            }
        }
        const ClipResult clip = clip_triangle(a, b, c, d.guard, polygon);
        if (clip == ClipResult::outside) {
            ++stats.triangles_culled;
            continue;
        }
        // Flat: lit once, with the face normal, at the centroid.
        const glm::vec3 flat_color =
            flat ? light_point(shade, (a.world + b.world + c.world) / 3.0f, face_normal(a, b, c)) : glm::vec3(0.0f);
        if (clip == ClipResult::inside) {
            emit(d, a, b, c, flat_color, out, stats);
            continue;
        }
        ++stats.triangles_clipped;
        for (int k = 1; k + 1 < polygon.count; ++k)
            emit(d, polygon.vertices[0], polygon.vertices[k], polygon.vertices[k + 1], flat_color, out, stats);
    }
}

}  // namespace raster::pipeline
