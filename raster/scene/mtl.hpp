// OBJ files with their MTL materials (obj.cpp, mtl.cpp): the pieces that the
// public load_obj_model joins, apart so that a fuzzer can give the files'
// bytes without a file system.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <tuple>

#include "raster/mesh_io.hpp"

namespace raster::scene {

// The bytes of a file an OBJ or MTL file names (an MTL file, a texture).
// Throws InputError(file, "open", ...) if it cannot be read.
using FileReader = std::function<std::string(const std::filesystem::path& file)>;

// Textures already read, by file, sRGB decode and clamping, so that a map
// named by several materials is decoded once.
using TextureCache = std::map<std::tuple<std::filesystem::path, bool, bool>, std::shared_ptr<const Texture>>;

// An MTL file's materials by name: Ka, Kd, Ks, Ns, Ke, d (or Tr), map_Kd,
// map_Ks, map_Ke, map_d (docs/mesh-files.md); map files relative to the MTL
// file. Throws InputError(file, "line N", ...) for a malformed record, and
// the texture's own errors.
std::map<std::string, SurfaceMaterial> parse_mtl(std::string_view text, const std::filesystem::path& file,
                                                 const FileReader& read, TextureCache& textures);

// An OBJ file as load_obj_model reads it, its mtllib files through `read`;
// without `materials`, its texture coordinates and vertex colors in one part
// of the default material, mtllib and usemtl skipped (a scene material
// replaces the file's).
Model parse_obj_model(std::string_view text, const std::filesystem::path& file, const LoadOptions& options,
                      const FileReader& read, bool materials = true);
Model load_obj_model(const std::filesystem::path& file, const LoadOptions& options, bool materials);

}  // namespace raster::scene
