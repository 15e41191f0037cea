// Scene files (docs/scene-format.md): reading one into values the renderer
// draws, and drawing it. Scene loading lives outside the pipeline core; the
// renderer itself never reads files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "raster/types.hpp"

namespace raster {

class Renderer;

struct ImageSettings {
    int width = 0;
    int height = 0;
    glm::vec3 background{0.0f};
};

struct SceneObject {
    std::shared_ptr<const Mesh> mesh;  // meshes loaded from one file are shared
    std::string material_name;
    Material material;
    glm::mat4 model{1.0f};
};

struct Scene {
    ImageSettings image;
    Camera camera;
    RenderOptions render;
    std::vector<Light> lights;
    std::map<std::string, Material> materials;
    std::vector<SceneObject> objects;
};

// Largest image side the scene format allows.
inline constexpr int max_image_side = 16384;

// Limits of the scene reader beyond the format's own, so that a small hostile
// file cannot ask for unbounded memory or time: the file is at most 16 MiB,
// JSON nests at most 32 levels (a scene needs 5), and the objects hold at
// most 2^24 (16,777,216) triangles in all, each object's mesh counted (a
// sphere of 16384 x 16384 would be 2^29 triangles and about 12 GiB). OBJ
// files have their own limits (mesh_io.hpp).
inline constexpr std::uintmax_t max_scene_file_bytes = std::uintmax_t(1) << 24;
inline constexpr int max_scene_json_depth = 32;
inline constexpr std::size_t max_scene_triangles = std::size_t(1) << 24;

// Reads and validates a scene file and every mesh it names (OBJ paths are
// relative to the scene file's folder). Throws InputError naming the file and
// the JSON path (or OBJ line) of the first problem, or a limit above passed.
Scene load_scene(const std::filesystem::path& file);

// The same, from JSON text; `file` is used in messages and to resolve mesh
// paths.
Scene parse_scene(const std::string& json_text, const std::filesystem::path& file);

// Clears `renderer` to the scene's background and draws every object.
void draw_scene(Renderer& renderer, const Scene& scene);

}  // namespace raster
