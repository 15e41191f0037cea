// Scene files (docs/scene-format.md): reading one into values the renderer
// draws, and drawing it. Scene loading lives outside the pipeline core; the
// renderer itself never reads files. load_scene and parse_scene are
// reentrant: any number of threads may load scenes at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "raster/export.hpp"
#include "raster/framebuffer.hpp"
#include "raster/limits.hpp"
#include "raster/mesh_io.hpp"
#include "raster/types.hpp"

namespace raster {

class Renderer;

// The scene's `image` block: the size a renderer for it should have (the
// scene does not create one) and the color it is cleared to.
struct ImageSettings {
    int width = 0;                  // pixels, 1 to max_image_side once loaded
    int height = 0;                 // pixels, 1 to max_image_side once loaded
    glm::vec3 background{0.0f};     // linear RGB
    float background_alpha = 1.0f;  // straight alpha, in [0, 1] (an RGBA background, version 2)
};

// One entry of `objects`: its parts (a primitive is one part; a mesh file
// yields one per glTF primitive or OBJ `usemtl` group, load_model), each
// with its material and its transform within the object, and the object's
// object-to-world matrix. A part is drawn with `model * part.transform`.
struct SceneObject {
    std::vector<ModelPart> parts;  // at least one once loaded; meshes loaded from one file are shared
    // The object's `material`, its key in Scene::materials, which every part
    // then has (a copy); empty when the parts keep the file's own materials.
    std::string material_name;
    glm::mat4 model{1.0f};  // from the object's `transform` (Transform::matrix())
};

// Everything a scene file says, validated and with every default filled in.
struct Scene {
    ImageSettings image;
    Camera camera;
    RenderOptions render;
    std::vector<Light> lights;                         // in file order
    std::map<std::string, SurfaceMaterial> materials;  // by name, with their maps (version 2)
    std::vector<SceneObject> objects;                  // in file order
    // render.samples: what a renderer for the scene takes as
    // RendererConfig::samples (it sizes the renderer, so it is not one of
    // the frame's RenderOptions).
    int samples = 1;
};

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
// relative to the scene file's folder; a file named twice is read once).
// Throws InputError naming the file and the JSON path (or OBJ line) of the
// first problem or of a limit above passed, InputError(FILE, "open", ...) if
// the scene file cannot be read, or InputError(FILE, "objects[i].mesh",
// "mesh file RESOLVED: reason") if a mesh file cannot be.
// `options` lowers the limits for this call (LoadOptions, mesh_io.hpp):
// its file size applies to the scene file and every OBJ file (0: each
// reader's own), its triangles to all objects together and to each OBJ file.
RASTER_API Scene load_scene(const std::filesystem::path& file, const LoadOptions& options = {});

// The same, from the JSON text (a std::string or any buffer as a
// string_view, such as an upload's bytes; not copied); `file` is used in
// messages and to resolve mesh paths (it need not exist).
RASTER_API Scene parse_scene(std::string_view json_text, const std::filesystem::path& file,
                             const LoadOptions& options = {});

// One whole frame of `scene`: begin_frame() with the scene's camera, lights,
// render options and background (color and alpha) (and `keep_depth` and
// `outputs`, FrameSetup), one draw() per part of each object in order, each
// with object id its index in scene.objects plus 1, end_frame().
// The renderer's size is the caller's choice (scene.image gives the size the
// file asks for). `scene` must outlive the call only. Throws raster::Error if
// a part has no mesh (only a Scene built by hand can lack one) or a draw()
// throws; the frame is then left open with the objects before it drawn.
RASTER_API void draw_scene(Renderer& renderer, const Scene& scene, bool keep_depth = true, OutputRequest outputs = {});

}  // namespace raster
