// A thumbnail without a scene file (docs/view.md): a model file loaded as a
// scene file naming it would load it, framed by a look-at camera on its
// bounding sphere and lit by a fixed rig that turns with the camera. What
// `raster view`, `{"view": ...}` batch jobs and Python's raster.view draw.
#pragma once

#include <filesystem>

#include <glm/vec3.hpp>

#include "raster/export.hpp"
#include "raster/mesh_io.hpp"
#include "raster/scene.hpp"

namespace raster {

struct ViewOptions {
    int width = 512;   // pixels, 1 to max_image_side
    int height = 512;  // pixels, 1 to max_image_side
    // Where the camera stands on the bounding sphere: turned `azimuth_deg`
    // about +Y from +Z toward +X, then raised `elevation_deg` toward +Y
    // (-90 to 90). 0 and 0 look along -Z, the front view of a Y-up model.
    float azimuth_deg = 30.0f;
    float elevation_deg = 20.0f;
    glm::vec3 background{0.25f};    // linear RGB (a mid gray, 137 of 255 once sRGB-encoded)
    float background_alpha = 1.0f;  // 0 to 1: below 1 the background is (partly) transparent
};

// The model's objects as `"objects": [{"mesh": MODEL}]` in a version 2 scene
// file loads them (materials from the file, the default material where it
// has none), framed with frame_view. Throws InputError as load_scene does
// (the model's own file and place for a malformed model; (MODEL, "open",
// reason) when it cannot be read), and raster::Error for options out of range.
RASTER_API Scene view_scene(const std::filesystem::path& model, const ViewOptions& options = {},
                            const LoadOptions& load = {});

// Sets `scene`'s image, camera, lights and render options as view_scene
// does, from the objects it has: the camera frames the sphere around their
// bounding box's center that holds every position; the light rig (ambient,
// key, fill and rim; docs/view.md) is placed relative to that camera; shading
// is per-pixel Blinn-Phong, two-sided, without culling, sRGB-encoded. Cheap
// (no file is read): a batch of views of one model loads it once. Throws
// raster::Error for a scene without objects, options out of range, or
// objects whose positions are all one point.
RASTER_API void frame_view(Scene& scene, const ViewOptions& options);

}  // namespace raster
