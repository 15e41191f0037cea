// Shadow maps (docs/scene-format.md, "Shadows"): the bias, too small (acne:
// stripes of self-shadow on lit surfaces), about right, and too large
// (peter-panning: shadows come loose from their casters); then PCF 1, 3
// and 5 on the same spot light, hard to soft edges.
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <raster/mesh_io.hpp>
#include <raster/renderer.hpp>

#include "common/options.hpp"
#include "common/render.hpp"

namespace {

using raster::Light;
using raster::LightType;

Light spot(float bias, int pcf, int resolution) {
    const glm::vec3 position{1.2f, 2.4f, 0.9f};
    Light light = raster::with_color({.type = LightType::spot,
                                      .position = position,
                                      .direction = glm::vec3(0.0f, 0.0f, 0.0f) - position,
                                      .cutoff_deg = 38.0f,
                                      .exponent = 2.0f},
                                     glm::vec3(1.0f, 0.95f, 0.85f));
    light.shadow = {.enabled = true, .resolution = resolution, .bias = bias, .pcf = pcf};
    return light;
}

struct Shot {
    Light light;
    std::string label;
};

void shadows(const demo::Options& options) {
    const raster::Mesh floor = raster::make_plane(6.0f, 1);
    const raster::Mesh sphere = raster::make_sphere(0.45f, 48, 96);
    const raster::Mesh cube = raster::make_cube(0.5f);
    const raster::Mesh torus = raster::make_torus(0.38f, 0.14f, 64, 32);
    const raster::Material& floor_material = demo::floor_material;
    const raster::Material& red = demo::red_material;
    const raster::Material& blue = demo::blue_material;
    const std::vector<std::vector<Shot>> rows{
        {{spot(0.00002f, 1, 1024), "bias 0.00002: acne"},
         {{spot(0.002f, 1, 1024)}, "bias 0.002: about right"},
         {{spot(0.12f, 1, 1024)}, "bias 0.12: peter-panning"}},
        {{{spot(0.004f, 1, 512)}, "PCF 1 (512^2, bias 0.004)"},
         {{spot(0.004f, 3, 512)}, "PCF 3"},
         {{spot(0.004f, 5, 512)}, "PCF 5"}},
    };
    const glm::mat4 lift = glm::mat4(1.0f);
    const std::vector<demo::Draw> draws{{floor, floor_material},
                                        {sphere, red, glm::translate(lift, {-0.6f, 0.45f, -0.2f})},
                                        {cube, blue, glm::translate(lift, {0.55f, 0.25f, -0.45f})},
                                        {torus, blue, glm::translate(lift, {0.35f, 0.6f, 0.55f})}};
    std::vector<raster::ShadowCaster> casters;
    for (const demo::Draw& draw : draws) casters.push_back({draw.mesh, draw.model});

    raster::Renderer renderer(options.size, options.size);
    demo::Sheet sheet{.title = "Shadows: the bias, then percentage-closer filtering",
                      .caption =
                          "One shadowed spot light and an ambient one; per-pixel Phong shading. Bias is in "
                          "units of the map's linear depth; PCF k averages the k x k texels around a point's.",
                      .rows = {}};
    for (const auto& shots : rows) {
        auto& row = sheet.rows.emplace_back();
        for (const Shot& shot : shots) {
            const Light lights[] = {{.type = LightType::ambient, .ambient = glm::vec3(0.25f)}, shot.light};
            raster::FrameSetup setup{
                .camera = {.eye = {0.0f, 2.3f, 3.6f}, .target = {0.0f, 0.3f, 0.0f}, .fov_y_deg = 42.0f},
                .lights = lights,
                .options = {},
                .background = demo::panel_background};
            setup.shadow_casters = casters;
            row.push_back(demo::render_panel(renderer, setup, draws, shot.label));
        }
    }
    demo::save(demo::compose(sheet), options, "shadows.png");
}

}  // namespace

int main(int argc, char** argv) {
    return demo::run(
        argc, argv,
        {.name = "shadows", .summary = "shadow maps: bias too small, right, too large; PCF 1, 3, 5 -> shadows.png"},
        shadows);
}
