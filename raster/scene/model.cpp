// Models, the parts a mesh file yields (mesh_io.hpp): their shared meshes and
// their merge into one mesh.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "raster/error.hpp"
#include "raster/mesh_io.hpp"
#include "scene/mesh_reading.hpp"

namespace raster {

std::size_t Model::triangle_count() const {
    std::size_t triangles = 0;
    for (const ModelPart& part : parts) triangles += part.mesh ? part.mesh->triangle_count() : 0;
    return triangles;
}

std::shared_ptr<const MeshView> share_mesh(Mesh mesh) {
    struct Owned {
        Mesh mesh;
        MeshView view;
    };
    auto owned = std::make_shared<Owned>(Owned{std::move(mesh), {}});
    owned->view = owned->mesh;
    return {owned, &owned->view};
}

Mesh merge_parts(const Model& model) {
    Mesh merged;
    bool uvs = true, colors = true;
    for (const ModelPart& part : model.parts) {
        if (!part.mesh) throw Error("merge_parts: a part has no mesh");
        uvs = uvs && part.mesh->uvs.size() == part.mesh->positions.size();
        colors = colors && part.mesh->colors.size() == part.mesh->positions.size();
    }
    for (const ModelPart& part : model.parts) {
        const MeshView& mesh = *part.mesh;
        if (mesh.positions.size() > std::numeric_limits<std::uint32_t>::max() - merged.positions.size())
            throw Error("merge_parts: more than 2^32 vertices in all");
        const auto base = std::uint32_t(merged.positions.size());
        const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(part.transform)));
        for (const glm::vec3& p : mesh.positions)
            merged.positions.push_back(glm::vec3(part.transform * glm::vec4(p, 1.0f)));
        // A mesh without normals (allowed by Mesh) leaves the merge without them too.
        if (mesh.normals.size() == mesh.positions.size()) {
            for (const glm::vec3& n : mesh.normals)
                merged.normals.push_back(scene::unit_or_up(glm::dvec3(normal_matrix * n)));
        }
        for (const std::uint32_t index : mesh.indices) merged.indices.push_back(base + index);
        if (uvs) merged.uvs.insert(merged.uvs.end(), mesh.uvs.begin(), mesh.uvs.end());
        if (colors) merged.colors.insert(merged.colors.end(), mesh.colors.begin(), mesh.colors.end());
    }
    if (merged.normals.size() != merged.positions.size()) compute_vertex_normals(merged);
    return merged;
}

}  // namespace raster
