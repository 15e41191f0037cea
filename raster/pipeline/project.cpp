#include "pipeline/project.hpp"

#include <cmath>

namespace raster::pipeline {

void project_vertices(std::span<const ClipVertex> vertices, const Viewport& viewport, const GuardBand& guard,
                      std::size_t first, std::size_t last, std::span<ProjectedVertex> out) {
    for (std::size_t i = first; i < last; ++i) {
        const glm::vec4& c = vertices[i].clip;
        ProjectedVertex& p = out[i];
        // Non-finite vertices drop their triangles before clipping
        // (renderer.hpp), so their outcode is never needed.
        if (!(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w))) {
            p.code = vertex_not_finite;
            continue;
        }
        p.code = outcode(c, guard);
        if (!to_window(c, viewport, p.window)) p.code |= vertex_no_window;
    }
}

void transform_project_vertices(const MeshView& mesh, const VertexTransform& xf, const Viewport& viewport,
                                const GuardBand& guard, std::size_t first, std::size_t last, std::span<ClipVertex> out,
                                std::span<ProjectedVertex> projected) {
    transform_positions(mesh, xf, first, last, out);
    project_vertices(out, viewport, guard, first, last, projected);
}

}  // namespace raster::pipeline
