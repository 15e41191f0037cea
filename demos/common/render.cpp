#include "common/render.hpp"

#include <algorithm>

#include <glm/common.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <raster/error.hpp>

namespace demo {

Panel render_panel(raster::Renderer& renderer, const raster::FrameSetup& setup, std::span<const Draw> draws,
                   std::string label) {
    renderer.begin_frame(setup);
    for (const Draw& draw : draws) renderer.draw(draw.mesh, draw.material, draw.model);
    renderer.end_frame();
    return Panel{renderer.framebuffer(), std::move(label)};
}

Fit fit_to_unit_box(const raster::Mesh& mesh) {
    if (mesh.positions.empty()) throw raster::Error("fit_to_unit_box: the mesh has no vertices");
    glm::vec3 low = mesh.positions.front(), high = low;
    for (const glm::vec3& p : mesh.positions) {
        low = glm::min(low, p);
        high = glm::max(high, p);
    }
    const glm::vec3 size = high - low;
    const float longest = std::max({size.x, size.y, size.z});
    if (!(longest > 0.0f)) throw raster::Error("fit_to_unit_box: the mesh has zero size");
    const float scale = 2.0f / longest;
    const glm::mat4 model = glm::translate(glm::scale(glm::mat4(1.0f), glm::vec3(scale)), -(low + high) * 0.5f);
    return Fit{model, size * (scale * 0.5f)};
}

}  // namespace demo
