// Drawing a scene read by load_scene: one frame, every object in file order.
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
        // Only a Scene assembled by hand can lack a mesh; load_scene always sets one.
        if (!object.mesh) throw Error("draw_scene: objects[" + std::to_string(i) + "] has no mesh");
        renderer.draw(*object.mesh, object.material, object.model);
    }
    renderer.end_frame();
}

}  // namespace raster
