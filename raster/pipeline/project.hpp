// Stage 1b, per-vertex projection: each transformed vertex's clip outcode
// (clip.hpp) and window position (setup.hpp), computed once per mesh vertex
// rather than once per triangle corner (a vertex of a closed mesh is a corner
// of about six triangles). Assembly classifies and sets up a triangle that no
// plane cuts from these alone; clipped triangles' new vertices still go
// through to_window in setup_triangle. Both are pure functions of the clip
// position, so the result is bit for bit what per-corner evaluation gives.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "pipeline/clip.hpp"
#include "pipeline/setup.hpp"
#include "pipeline/vertex.hpp"

namespace raster::pipeline {

// Flags above the outcode bits (clip.hpp uses bits 0-9).
inline constexpr std::uint32_t vertex_not_finite = 1u << 30;  // a clip coordinate is NaN or infinite
inline constexpr std::uint32_t vertex_no_window = 1u << 31;   // to_window() rejected it

struct ProjectedVertex {
    WindowVertex window;  // valid unless code has vertex_no_window
    std::uint32_t code;   // outcode(clip), or vertex_not_finite alone
};

// Projects vertices[first, last) into out[first, last); ranges are
// independent, so they can run on several threads at once.
void project_vertices(std::span<const ClipVertex> vertices, const Viewport& viewport, const GuardBand& guard,
                      std::size_t first, std::size_t last, std::span<ProjectedVertex> out);

// Transforms vertices [first, last) of `mesh` (transform_positions,
// vertex.hpp: no lighting) into out[first, last) and projects them into
// projected[first, last). This is the reference, one vertex at a time; each
// SIMD backend's Backend::transform_project does the same over its lanes
// (transform_lanes.inl), bit for bit.
void transform_project_vertices(const MeshView& mesh, const VertexTransform& xf, const Viewport& viewport,
                                const GuardBand& guard, std::size_t first, std::size_t last, std::span<ClipVertex> out,
                                std::span<ProjectedVertex> projected);
using TransformProject = decltype(&transform_project_vertices);

}  // namespace raster::pipeline
