// Drawing a scene read by load_scene: one frame, every object in file order,
// one draw per part with its own material; the blended parts after all the
// others, farthest first (docs/scene-format.md, "Transparency").
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "raster/bounds.hpp"
#include "raster/error.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"

namespace raster {

void draw_scene(Renderer& renderer, const Scene& scene, bool keep_depth, OutputRequest outputs) {
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const SceneObject& object = scene.objects[i];
        for (std::size_t p = 0; p < object.parts.size(); ++p) {
            // Only a Scene assembled by hand can lack a mesh; load_scene always sets one.
            if (!object.parts[p].mesh) {
                throw Error("draw_scene: objects[" + std::to_string(i) + "].parts[" + std::to_string(p) +
                            "] has no mesh");
            }
        }
    }
    const auto blended = [](const ModelPart& part) { return part.material.alpha_mode == AlphaMode::blend; };
    // Every part drawn but the blended ones casts shadows (the scene format),
    // a masked one where its alpha test keeps it;
    // listed only when a light asks, so an unshadowed frame allocates nothing.
    std::vector<ShadowCaster> casters;
    if (std::any_of(scene.lights.begin(), scene.lights.end(), [](const Light& l) { return l.shadow.enabled; })) {
        for (const SceneObject& object : scene.objects)
            for (const ModelPart& part : object.parts)
                if (!blended(part)) casters.push_back({*part.mesh, object.model * part.transform, &part.material});
    }
    // The draws below: every part but the blended ones with no positions.
    std::size_t draws = 0;
    for (const SceneObject& object : scene.objects)
        for (const ModelPart& part : object.parts) draws += !blended(part) || !part.mesh->positions.empty();
    const FrameSetup setup{
        scene.camera, scene.lights, scene.render, scene.image.background, keep_depth, scene.image.background_alpha,
        casters,      outputs,      draws};
    renderer.begin_frame(setup);
    // The contract sorts objects (scene objects, whose box holds every part),
    // not a mesh file's parts; an object's blended parts follow in order.
    struct Later {
        float distance;  // of the object's box center along the view axis
        std::size_t object;
    };
    std::vector<Later> later;
    const glm::mat4 view = scene.camera.view();
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const SceneObject& object = scene.objects[i];
        for (const ModelPart& part : object.parts)
            if (!blended(part))
                renderer.draw_surface(*part.mesh, part.material, object.model * part.transform, std::uint32_t(i + 1));
        // The box is a pass over every position: only an object with blended parts needs it.
        if (std::none_of(object.parts.begin(), object.parts.end(), blended)) continue;
        std::optional<Box> box;
        for (const ModelPart& part : object.parts) {
            if (part.mesh->positions.empty()) continue;
            const Box b = bounding_box(*part.mesh, object.model * part.transform);
            box = box ? Box{glm::min(box->min, b.min), glm::max(box->max, b.max)} : b;
        }
        if (box) later.push_back({-(view * glm::vec4(box->center(), 1.0f)).z, i});
    }
    std::stable_sort(later.begin(), later.end(),
                     [](const Later& a, const Later& b) { return a.distance > b.distance; });
    for (const Later& l : later)
        for (const ModelPart& part : scene.objects[l.object].parts)
            if (blended(part) && !part.mesh->positions.empty())
                renderer.draw_surface(*part.mesh, part.material, scene.objects[l.object].model * part.transform,
                                      std::uint32_t(l.object + 1));
    renderer.end_frame();
}

}  // namespace raster
