// Drawing a scene read by load_scene: one frame, every object in file order,
// one draw per part with its own material; the blended parts after all the
// others, farthest first (docs/scene-format.md, "Transparency").
#include <algorithm>
#include <cstddef>
#include <cstdint>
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
    // Every part drawn but the blended ones casts shadows (the scene format);
    // listed only when a light asks, so an unshadowed frame allocates nothing.
    std::vector<ShadowCaster> casters;
    if (std::any_of(scene.lights.begin(), scene.lights.end(), [](const Light& l) { return l.shadow.enabled; })) {
        for (const SceneObject& object : scene.objects)
            for (const ModelPart& part : object.parts)
                if (!blended(part)) casters.push_back({part.mesh.get(), object.model * part.transform});
    }
    const FrameSetup setup{
        scene.camera, scene.lights, scene.render, scene.image.background, keep_depth, scene.image.background_alpha,
        casters,      outputs};
    renderer.begin_frame(setup);
    // A mesh file's parts are sorted each by its own box: a glTF primitive
    // or an OBJ group is the "object" a viewer sorts.
    struct Later {
        float distance;  // of the box center along the view axis
        const ModelPart* part;
        glm::mat4 model;
        std::uint32_t object_id;
    };
    std::vector<Later> later;
    const glm::mat4 view = scene.camera.view();
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        for (const ModelPart& part : scene.objects[i].parts) {
            const glm::mat4 model = scene.objects[i].model * part.transform;
            const auto id = std::uint32_t(i + 1);
            if (!blended(part)) {
                renderer.draw_surface(*part.mesh, part.material, model, id);
            } else if (!part.mesh->positions.empty()) {
                const glm::vec4 center = view * glm::vec4(bounding_box(*part.mesh, model).center(), 1.0f);
                later.push_back({-center.z, &part, model, id});
            }
        }
    }
    std::stable_sort(later.begin(), later.end(),
                     [](const Later& a, const Later& b) { return a.distance > b.distance; });
    for (const Later& l : later) renderer.draw_surface(*l.part->mesh, l.part->material, l.model, l.object_id);
    renderer.end_frame();
}

}  // namespace raster
