// One scene under each light type alone, then all of them: what each term of
// the lighting equation (docs/scene-format.md) contributes. Per-pixel Phong
// shading throughout, so the falloff of point and spot lights is exact. The
// directional and spot lights cast shadows (docs/shadows.md); point lights
// have no shadow maps.
#include <array>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <raster/mesh_io.hpp>
#include <raster/renderer.hpp>

#include "common/options.hpp"
#include "common/render.hpp"

namespace {

using raster::Light;
using raster::LightType;

constexpr glm::vec3 point_position{0.3f, 1.6f, 0.9f};
constexpr glm::vec3 spot_position{-0.3f, 1.75f, 0.6f};
constexpr glm::vec3 spot_target{-0.1f, 0.0f, -0.1f};

// The directional and spot lights' maps. Each bias is about the least that
// leaves the sphere and torus free of acne at this resolution and filter
// (docs/shadows.md, "The lights demo's bias").
constexpr raster::ShadowMapping directional_shadow{.enabled = true, .resolution = 1024, .bias = 0.006f, .pcf = 3};
constexpr raster::ShadowMapping spot_shadow{.enabled = true, .resolution = 1024, .bias = 0.002f, .pcf = 3};

Light ambient(float level) { return {.type = LightType::ambient, .ambient = glm::vec3(level)}; }

Light directional(float level) {
    return {.type = LightType::directional,
            .direction = {-1.0f, -2.0f, -0.6f},
            .diffuse = glm::vec3(level),
            .specular = glm::vec3(level),
            .shadow = directional_shadow};
}

Light point(glm::vec3 attenuation, float level = 1.0f) {
    return {.type = LightType::point,
            .position = point_position,
            .diffuse = glm::vec3(level),
            .specular = glm::vec3(level),
            .attenuation = attenuation};
}

Light spot(float cutoff_deg, float exponent, float level = 1.0f) {
    return {.type = LightType::spot,
            .position = spot_position,
            .direction = spot_target - spot_position,
            .diffuse = glm::vec3(level),
            .specular = glm::vec3(level),
            .cutoff_deg = cutoff_deg,
            .exponent = exponent,
            .shadow = spot_shadow};
}

struct Shot {
    std::vector<Light> lights;
    std::string label;
};

void lights(const demo::Options& options) {
    const raster::Mesh floor = raster::make_plane(6.0f, 1);
    const raster::Mesh sphere = raster::make_sphere(0.5f, 48, 96);
    const raster::Mesh torus = raster::make_torus(0.38f, 0.16f, 64, 32);
    const raster::Mesh marker = raster::make_sphere(0.05f, 8, 16);
    const raster::Material& floor_material = demo::floor_material;
    const raster::Material& red = demo::red_material;
    const raster::Material& blue = demo::blue_material;
    // Unlit white (no reflectance, emission only): where a light sits.
    const raster::Material glow{.ambient = glm::vec3(0.0f), .diffuse = glm::vec3(0.0f), .emission = glm::vec3(1.0f)};

    const float all = 0.6f;  // each light's strength in "all together", so the sum stays below white
    const std::vector<std::vector<Shot>> rows{
        {{{ambient(0.5f)}, "ambient only: no shape, no shadow side"},
         {{directional(1.0f)}, "directional, from upper right"},
         {{ambient(all * 0.5f), directional(all), point({0, 0, 0.4f}, all), spot(30, 20, all)},
          "all four, each at 60%"}},
        {{{point({1, 0, 0})}, "point, att (1,0,0): constant"},
         {{point({0, 0.6f, 0})}, "point, att (0,0.6,0): linear 1/d"},
         {{point({0, 0, 0.4f})}, "point, att (0,0,0.4): quadratic 1/d^2"}},
        {{{spot(18, 0)}, "spot, cutoff 18, exponent 0"},
         {{spot(30, 0)}, "spot, cutoff 30, exponent 0"},
         {{spot(30, 20)}, "spot, cutoff 30, exponent 20"}},
    };

    raster::Renderer renderer(options.size, options.size);
    demo::Sheet sheet{.title = "Lights: each type alone, then together",
                      .caption =
                          "Floor, sphere and torus; per-pixel Phong shading. The white dot marks a point or "
                          "spot light. Attenuation (a,b,c) scales a light by 1/(a + b d + c d^2), d the "
                          "distance; a spot's exponent softens its cone. Directional and spot lights cast "
                          "shadows (1024^2 maps, PCF 3); point lights do not.",
                      .rows = {}};
    for (const auto& shots : rows) {
        auto& row = sheet.rows.emplace_back();
        for (const Shot& shot : shots) {
            std::vector<demo::Draw> draws{{floor, floor_material},
                                          {sphere, red, glm::translate(glm::mat4(1.0f), {-0.55f, 0.5f, -0.1f})},
                                          {torus, blue, glm::translate(glm::mat4(1.0f), {0.7f, 0.16f, 0.35f})}};
            // The scene casts shadows, the light markers do not (a spot inside
            // its own marker would see nothing else).
            std::vector<raster::ShadowCaster> casters;
            for (const demo::Draw& draw : draws) casters.push_back({draw.mesh, draw.model});
            for (const Light& light : shot.lights)
                if (light.type == LightType::point || light.type == LightType::spot)
                    draws.push_back({marker, glow, glm::translate(glm::mat4(1.0f), light.position)});
            raster::FrameSetup setup{
                .camera = {.eye = {0.0f, 2.3f, 3.6f}, .target = {0.0f, 0.3f, 0.0f}, .fov_y_deg = 42.0f},
                .lights = shot.lights,
                .options = {},
                .background = demo::panel_background};
            setup.shadow_casters = casters;
            row.push_back(demo::render_panel(renderer, setup, draws, shot.label));
        }
    }
    demo::save(demo::compose(sheet), options, "lights.png");
}

}  // namespace

int main(int argc, char** argv) {
    return demo::run(argc, argv,
                     {.name = "lights",
                      .summary = "ambient, directional, point (3 attenuations), spot (3 cones), all -> lights.png"},
                     lights);
}
