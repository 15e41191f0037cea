// Rendering one panel of a demo.
#pragma once

#include <span>
#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <raster/renderer.hpp>

#include "common/sheet.hpp"

namespace demo {

// The clear color of every demo panel (linear RGB): a dark blue-grey, a
// little lighter than the sheet around it so each panel's edge shows.
inline constexpr glm::vec3 panel_background{0.08f, 0.085f, 0.105f};

// The materials of the lights and shadows demos' floor, sphere and torus.
inline constexpr raster::Material floor_material{
    .ambient = glm::vec3(0.6f), .diffuse = glm::vec3(0.6f), .specular = glm::vec3(0.1f), .shininess = 8.0f};
inline constexpr raster::Material red_material{
    .ambient = {0.8f, 0.28f, 0.22f}, .diffuse = {0.8f, 0.28f, 0.22f}, .specular = glm::vec3(0.6f), .shininess = 40.0f};
inline constexpr raster::Material blue_material{
    .ambient = {0.25f, 0.5f, 0.85f}, .diffuse = {0.25f, 0.5f, 0.85f}, .specular = glm::vec3(0.6f), .shininess = 40.0f};

struct Draw {
    const raster::Mesh& mesh;
    const raster::Material& material;
    glm::mat4 model{1.0f};
};

// One frame of `draws` under `setup`, copied out of `renderer` with `label`.
Panel render_panel(raster::Renderer& renderer, const raster::FrameSetup& setup, std::span<const Draw> draws,
                   std::string label);

}  // namespace demo
