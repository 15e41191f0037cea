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

}  // namespace raster::pipeline
