#include "pipeline/vertex.hpp"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace raster::pipeline {

VertexTransform::VertexTransform(const glm::mat4& m, const glm::mat4& vp)
    : model(m), view_projection(vp * m), normal_matrix(glm::transpose(glm::inverse(glm::mat3(m)))) {}

void transform_vertices(const MeshView& mesh, const VertexTransform& xf, Shading shading, const ShadeParams& shade,
                        std::span<const ShadeLight> lights, std::vector<ClipVertex>& out, LightVertices light) {
    out.resize(mesh.positions.size());
    transform_vertices(mesh, xf, shading, shade, lights, 0, out.size(), out, light);
}

void transform_vertices(const MeshView& mesh, const VertexTransform& xf, Shading shading, const ShadeParams& shade,
                        std::span<const ShadeLight> lights, std::size_t first, std::size_t last,
                        std::span<ClipVertex> out, LightVertices light) {
    transform_positions(mesh, xf, first, last, out);
    // Lit in a second pass over the range (4096 vertices, 208 KiB, still in
    // cache), so a backend can light a lane-set of vertices at once.
    if (!mesh.normals.empty() && shading == Shading::gouraud)
        light(shade, lights, out.subspan(first, last - first), {});
}

void transform_positions(const MeshView& mesh, const VertexTransform& xf, std::size_t first, std::size_t last,
                         std::span<ClipVertex> out) {
    const bool has_normals = !mesh.normals.empty();
    for (std::size_t i = first; i < last; ++i) {
        const glm::vec4 p(mesh.positions[i], 1.0f);
        ClipVertex& v = out[i];
        v.clip = xf.view_projection * p;
        v.world = glm::vec3(xf.model * p);
        v.normal = has_normals ? glm::normalize(xf.normal_matrix * mesh.normals[i]) : glm::vec3(0.0f);
        v.color = glm::vec3(0.0f);
    }
}

}  // namespace raster::pipeline
