// GLSL 3.30 core sources for the llvmpipe reference renderer: the scene
// format's lighting equation (docs/scene-format.md, "The lighting equation"),
// written a second time, independently of raster/pipeline/lighting.hpp, so the
// parity test compares two implementations of the contract rather than one
// implementation with itself.
#pragma once

#include <compare>
#include <span>
#include <string>

#include "raster/types.hpp"

namespace raster::llvmpipe {

// What a surface draw's program compiles in (docs/textures.md): the maps it
// samples, its alpha test or blending. The default is the untextured
// program, whose source is the same as before surfaces existed.
struct SurfaceFeatures {
    bool surface = false;  // texture coordinates, vertex colors and the lighting split
    bool diffuse_map = false, specular_map = false, emission_map = false, alpha_map = false;
    bool mask = false;   // discard below u_alpha_cutoff
    bool blend = false;  // alpha out, and lit without shadows (the contract's "Shadows")

    auto operator<=>(const SurfaceFeatures&) const = default;
};

// The shading mode, reflection model, two-sided lighting, sRGB encoding,
// the number and types of the lights and the surface features are compiled
// in as constants (one program per kind of draw), the way a GL application
// specializes its shaders; the lights' values stay uniforms (u_lights[i], in
// the order of `lights`).
std::string vertex_shader_source(const RenderOptions& options, std::span<const Light> lights,
                                 const SurfaceFeatures& surface = {});
std::string fragment_shader_source(const RenderOptions& options, std::span<const Light> lights,
                                   const SurfaceFeatures& surface = {});
// The shadow maps' depth-only program (u_light_mvp, u_light_model_view,
// u_near, u_far): linear depth into an R32F color target.
std::string depth_vertex_shader_source();
std::string depth_fragment_shader_source();

}  // namespace raster::llvmpipe
