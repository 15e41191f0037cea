// Drawing a scene read by load_scene: one frame, every object in file order,
// one draw per part with its own material.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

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
    // Every part drawn casts shadows (the scene format: every object casts);
    // listed only when a light asks, so an unshadowed frame allocates nothing.
    std::vector<ShadowCaster> casters;
    if (std::any_of(scene.lights.begin(), scene.lights.end(), [](const Light& l) { return l.shadow.enabled; })) {
        for (const SceneObject& object : scene.objects)
            for (const ModelPart& part : object.parts)
                casters.push_back({part.mesh.get(), object.model * part.transform});
    }
    const FrameSetup setup{
        scene.camera, scene.lights, scene.render, scene.image.background, keep_depth, scene.image.background_alpha,
        casters,      outputs};
    renderer.begin_frame(setup);
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
        for (const ModelPart& part : scene.objects[i].parts)
            renderer.draw_surface(*part.mesh, part.material, scene.objects[i].model * part.transform,
                                  std::uint32_t(i + 1));
    renderer.end_frame();
}

}  // namespace raster
