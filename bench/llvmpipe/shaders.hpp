// GLSL 3.30 core sources for the llvmpipe reference renderer: the scene
// format's lighting equation (docs/scene-format.md, "The lighting equation"),
// written a second time, independently of raster/pipeline/lighting.hpp, so the
// parity test compares two implementations of the contract rather than one
// implementation with itself.
#pragma once

#include <span>
#include <string>

#include "raster/types.hpp"

namespace raster::llvmpipe {

// The shading mode, reflection model, two-sided lighting, sRGB encoding and
// the number and types of the lights are compiled in as constants (one
// program per scene), the way a GL application specializes its shaders; the
// lights' values stay uniforms (u_lights[i], in the order of `lights`).
std::string vertex_shader_source(const RenderOptions& options, std::span<const Light> lights);
std::string fragment_shader_source(const RenderOptions& options, std::span<const Light> lights);
// The shadow maps' depth-only program (u_light_mvp, u_light_model_view,
// u_near, u_far): linear depth into an R32F color target.
std::string depth_vertex_shader_source();
std::string depth_fragment_shader_source();

}  // namespace raster::llvmpipe
