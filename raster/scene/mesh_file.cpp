// Mesh files by extension (mesh_io.hpp).
#include <algorithm>
#include <cctype>
#include <string>

#include "raster/mesh_io.hpp"
#include "scene/mesh_reading.hpp"

namespace raster {

MeshFileKind mesh_file_kind(const std::filesystem::path& file) {
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (extension == ".ply") return MeshFileKind::ply;
    if (extension == ".stl") return MeshFileKind::stl;
    if (extension == ".gltf" || extension == ".glb") return MeshFileKind::gltf;
    return MeshFileKind::obj;
}

Mesh load_mesh_file(const std::filesystem::path& file, const LoadOptions& options) {
    switch (mesh_file_kind(file)) {
        case MeshFileKind::ply: return load_ply(file, options);
        case MeshFileKind::stl: return load_stl(file, options);
        case MeshFileKind::gltf: return merge_parts(load_gltf(file, options));
        case MeshFileKind::obj: break;
    }
    return load_obj(file, options);
}

Model load_model(const std::filesystem::path& file, const LoadOptions& options) {
    if (mesh_file_kind(file) == MeshFileKind::gltf) return load_gltf(file, options);
    if (mesh_file_kind(file) == MeshFileKind::obj) return load_obj_model(file, options);
    return scene::one_part(load_mesh_file(file, options));
}

}  // namespace raster
