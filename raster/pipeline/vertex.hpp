// Stage 1, vertex transform: object space to clip space (model, view,
// projection), plus the world-space position and normal that lighting needs.
// Normals use the inverse transpose of the model matrix so they stay
// perpendicular to surfaces under non-uniform scale.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/lighting.hpp"
#include "raster/types.hpp"

namespace raster::pipeline {

// A vertex between the vertex stage and setup. Clipping interpolates every
// field linearly in clip space, which is linear in world space too.
struct ClipVertex {
    glm::vec4 clip;
    glm::vec3 world;
    glm::vec3 normal;  // unit, world space
    glm::vec3 color;   // Gouraud: lit and clamped to [0, 1] (a surface draw's: the ambient + diffuse part)
};

// What a surface draw (rasterize.hpp, DrawRecord::surface) has besides
// ClipVertex: kept apart, so untextured draws carry none of it through
// the vertex stage, clipping and setup.
struct VertexSurface {
    glm::vec2 uv;        // texture coordinates ((0, 0) where the mesh has none)
    glm::vec4 color;     // linear RGBA vertex color (white where the mesh has none)
    glm::vec3 specular;  // Gouraud: the lit specular part, clamped to [0, 1]
};

struct VertexTransform {
    glm::mat4 model;
    glm::mat4 view_projection;
    glm::mat3 normal_matrix;  // inverse transpose of the model's upper 3x3

    VertexTransform(const glm::mat4& model, const glm::mat4& view_projection);
};

// Transforms every vertex of `mesh` into `out` (resized, capacity reused).
// With Gouraud shading and normals present, each vertex is lit here by
// `light` with `lights` (shade's own, lighting.hpp) and its color clamped,
// as fixed-function OpenGL does.
void transform_vertices(const MeshView& mesh, const VertexTransform& xf, Shading shading, const ShadeParams& shade,
                        std::span<const ShadeLight> lights, std::vector<ClipVertex>& out,
                        LightVertices light = light_vertices);

// The same for vertices [first, last) only, into out[first, last) (`out`
// already holds every vertex): ranges are independent, so they can run on
// several threads at once.
void transform_vertices(const MeshView& mesh, const VertexTransform& xf, Shading shading, const ShadeParams& shade,
                        std::span<const ShadeLight> lights, std::size_t first, std::size_t last,
                        std::span<ClipVertex> out, LightVertices light = light_vertices);

// The transform alone, for vertices [first, last): every field but the
// Gouraud color, which it sets to 0.
void transform_positions(const MeshView& mesh, const VertexTransform& xf, std::size_t first, std::size_t last,
                         std::span<ClipVertex> out);

}  // namespace raster::pipeline
