// Drawing a scene read by load_scene: one frame, every object in file order,
// one draw per part with its own material.
#include <cstddef>
#include <string>

#include "raster/error.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"

namespace raster {

void draw_scene(Renderer& renderer, const Scene& scene, bool keep_depth) {
    const FrameSetup setup{scene.camera, scene.lights, scene.render, scene.image.background, keep_depth};
    renderer.begin_frame(setup);
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const SceneObject& object = scene.objects[i];
        for (std::size_t p = 0; p < object.parts.size(); ++p) {
            const ModelPart& part = object.parts[p];
            // Only a Scene assembled by hand can lack a mesh; load_scene always sets one.
            if (!part.mesh) {
                throw Error("draw_scene: objects[" + std::to_string(i) + "].parts[" + std::to_string(p) +
                            "] has no mesh");
            }
            renderer.draw_surface(*part.mesh, part.material, object.model * part.transform);
        }
    }
    renderer.end_frame();
}

}  // namespace raster
