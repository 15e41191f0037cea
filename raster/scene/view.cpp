// Framing and lighting a model for a thumbnail (raster/view.hpp, docs/view.md).
#include "raster/view.hpp"

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <nlohmann/json.hpp>

#include "raster/bounds.hpp"
#include "raster/error.hpp"
#include "raster/limits.hpp"

namespace raster {

namespace {

// A number as a message shows it: shortest round-trip form ("91", "0.5").
std::string number_text(float value) {
    char text[32];
    return std::string(text, std::to_chars(text, text + sizeof text, value).ptr);
}

void check_options(const ViewOptions& options) {
    const auto side = [](int s) { return s >= 1 && s <= max_image_side; };
    if (!side(options.width) || !side(options.height))
        throw Error("view: the image is " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                    ", expected each side from 1 to " + std::to_string(max_image_side));
    if (!std::isfinite(options.azimuth_deg))
        throw Error("view: the azimuth is " + number_text(options.azimuth_deg) + ", expected a finite angle");
    if (!(options.elevation_deg >= -90.0f && options.elevation_deg <= 90.0f))
        throw Error("view: the elevation is " + number_text(options.elevation_deg) + ", expected -90 to 90 degrees");
    for (int c = 0; c < 3; ++c) {
        if (!(options.background[c] >= 0.0f && options.background[c] <= 1.0f))
            throw Error("view: the background's channel " + std::to_string(c) + " is " +
                        number_text(options.background[c]) + ", expected 0 to 1");
    }
    if (!(options.background_alpha >= 0.0f && options.background_alpha <= 1.0f))
        throw Error("view: the background's alpha is " + number_text(options.background_alpha) + ", expected 0 to 1");
}

// The sphere around the objects' parts' common bounding box's center that
// holds every position (bounding_sphere's rule, over all of them).
Sphere objects_sphere(const Scene& scene) {
    Box box{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
    for (const SceneObject& object : scene.objects) {
        for (const ModelPart& part : object.parts) {
            const Box b = bounding_box(*part.mesh, object.model * part.transform);
            box.min = glm::min(box.min, b.min);
            box.max = glm::max(box.max, b.max);
        }
    }
    Sphere sphere{box.center(), 0.0f};
    for (const SceneObject& object : scene.objects) {
        for (const ModelPart& part : object.parts) {
            const glm::mat4 model = object.model * part.transform;
            for (const glm::vec3& p : part.mesh->positions)
                sphere.radius =
                    std::max(sphere.radius, glm::length(glm::vec3(model * glm::vec4(p, 1.0f)) - sphere.center));
        }
    }
    return sphere;
}

Light directional(const glm::vec3& toward_light, float diffuse, float specular) {
    Light light{.type = LightType::directional, .direction = -glm::normalize(toward_light)};
    light.diffuse = glm::vec3(diffuse);
    light.specular = glm::vec3(specular);
    return light;
}

}  // namespace

void frame_view(Scene& scene, const ViewOptions& options) {
    check_options(options);
    if (scene.objects.empty()) throw Error("view: the scene has no objects to frame");
    const Sphere sphere = objects_sphere(scene);
    if (!(sphere.radius > 0.0f))
        throw Error("view: every position of the model is the same point; there is nothing to frame");
    const float azimuth = glm::radians(options.azimuth_deg), elevation = glm::radians(options.elevation_deg);
    const glm::vec3 to_eye(std::cos(elevation) * std::sin(azimuth), std::sin(elevation),
                           std::cos(elevation) * std::cos(azimuth));
    scene.image.width = options.width;
    scene.image.height = options.height;
    scene.image.background = options.background;
    scene.image.background_alpha = options.background_alpha;
    scene.camera = frame_sphere(sphere, options.width, options.height, -to_eye);

    // The rig turns with the camera, so every view of a model is lit alike:
    // a key light from above the camera's left shoulder, a weaker fill from
    // its right without highlights, a rim light from behind and above.
    const glm::vec3 back = glm::normalize(scene.camera.eye - scene.camera.target);
    const glm::vec3 right = glm::normalize(glm::cross(scene.camera.up, back));
    const glm::vec3 up = glm::cross(back, right);
    scene.lights = {
        Light{.type = LightType::ambient, .ambient = glm::vec3(0.1f)},
        directional(-0.5f * right + 0.6f * up + 0.6f * back, 0.6f, 0.5f),
        directional(0.7f * right + 0.5f * back, 0.2f, 0.0f),
        directional(0.2f * right + 0.5f * up - 0.8f * back, 0.3f, 0.3f),
    };
    scene.render = RenderOptions{.shading = Shading::phong,
                                 .reflection = Reflection::blinn_phong,
                                 .two_sided = true,
                                 .cull = Cull::none,
                                 .srgb = true};
}

Scene view_scene(const std::filesystem::path& model, const ViewOptions& options, const LoadOptions& load) {
    check_options(options);
    // A model that cannot be opened is reported as the model's own error, not
    // as the place in the scene text below that names it.
    errno = 0;
    if (const std::unique_ptr<std::FILE, int (*)(std::FILE*)> stream(std::fopen(model.c_str(), "rb"), &std::fclose);
        !stream)
        throw InputError(model.string(), "open", std::string("cannot read file: ") + std::strerror(errno));
    // Loaded as a version 2 scene file naming it loads it, so that a model's
    // materials and parts are read by the one reader; the camera is replaced.
    const nlohmann::json document = {
        {"format", 2},
        {"image", {{"width", options.width}, {"height", options.height}}},
        {"camera", {{"eye", {0, 0, 1}}, {"target", {0, 0, 0}}}},
        {"objects", {{{"mesh", model.filename().string()}}}},
    };
    Scene scene;
    try {
        scene = parse_scene(document.dump(), model, load);
    } catch (const InputError& e) {
        // The scene text is ours: the model's own file and place say it all.
        if (e.origin().empty()) throw;
        throw InputError(e.file(), e.place(), e.message());
    }
    frame_view(scene, options);
    return scene;
}

}  // namespace raster
