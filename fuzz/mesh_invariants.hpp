// What the mesh readers' fuzz targets check (fuzz_ply, fuzz_stl, fuzz_gltf,
// fuzz_obj_mtl): a mesh that satisfies raster::Mesh's invariants
// (types.hpp), a model of such meshes with consistent textures, or an
// InputError naming a place in the file.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "raster/error.hpp"
#include "raster/mesh_io.hpp"
#include "raster/types.hpp"

inline void check_mesh(const raster::MeshView& mesh) {
    const std::size_t n = mesh.positions.size();
    if (mesh.indices.size() % 3 != 0 || mesh.normals.size() != n) std::abort();
    if (!mesh.uvs.empty() && mesh.uvs.size() != n) std::abort();
    if (!mesh.colors.empty() && mesh.colors.size() != n) std::abort();
    for (const std::uint32_t index : mesh.indices)
        if (index >= n) std::abort();
    for (const glm::vec3& p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
    for (const glm::vec3& v : mesh.normals)
        if (!(std::fabs(v.x * v.x + v.y * v.y + v.z * v.z - 1.0f) < 1e-3f)) std::abort();
    for (const glm::vec4& c : mesh.colors)
        for (int k = 0; k < 4; ++k)
            if (!(c[k] >= 0.0f && c[k] <= 1.0f)) std::abort();
}

// "line N", "byte N" or "facet N (byte M)"; a glTF file's JSON pointer or
// "top level"; a texture's "image"; "open" for a file a model names.
inline void check_place(const raster::InputError& e) {
    const std::string& place = e.place();
    for (const char* start : {"line ", "byte ", "facet ", "/", "top level", "image", "open"})
        if (place.rfind(start, 0) == 0) return;
    std::abort();
}

// A model's parts and their textures: each level half the one above
// (rounding down, at least 1), its texels as many as its size.
inline void check_model(const raster::Model& model) {
    if (model.parts.empty()) std::abort();
    for (const raster::ModelPart& part : model.parts) {
        if (!part.mesh) std::abort();
        check_mesh(*part.mesh);
        const raster::SurfaceMaterial& m = part.material;
        for (const auto* map : {&m.diffuse_map, &m.specular_map, &m.emission_map, &m.alpha_map}) {
            if (!*map) continue;
            const raster::Texture& t = **map;
            if (t.levels.empty()) std::abort();
            for (std::size_t k = 0; k < t.levels.size(); ++k) {
                const raster::TextureLevel& level = t.levels[k];
                if (level.width < 1 || level.height < 1 ||
                    level.texels.size() != std::size_t(level.width) * std::size_t(level.height) ||
                    level.packed.size() != 2 * level.texels.size())
                    std::abort();
                if (k > 0 && (level.width != std::max(1, t.levels[k - 1].width / 2) ||
                              level.height != std::max(1, t.levels[k - 1].height / 2)))
                    std::abort();
            }
        }
    }
}
