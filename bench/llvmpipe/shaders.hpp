// GLSL 3.30 core sources for the llvmpipe reference renderer: the scene
// format's lighting equation (docs/scene-format.md, "The lighting equation"),
// written a second time, independently of raster/pipeline/lighting.hpp, so the
// parity test compares two implementations of the contract rather than one
// implementation with itself.
#pragma once

#include <string>

#include "raster/types.hpp"

namespace raster::llvmpipe {

// Lights the shader holds (ambient ones included); a scene with more is refused.
inline constexpr int max_lights = 16;

// The shading mode, reflection model, two-sided lighting and sRGB encoding are
// compiled in as constants (one program per scene), the way a GL application
// would specialize its shaders.
std::string vertex_shader_source(const RenderOptions& options);
std::string fragment_shader_source(const RenderOptions& options);

}  // namespace raster::llvmpipe
