// Stage 3 over lanes: primitive assembly's culling and triangle setup of a
// group of input triangles at a time (setup_lanes.inl, one copy per SIMD
// backend), bit for bit what place_triangle and finish_setup (setup.hpp)
// compute one triangle at a time, which stay the reference.
//
// Lanes compute in 32-bit integers and floats. The reference's doubled area
// and edge constants are 64-bit and its 1 / area is formed in double; both
// are exact in 32 bits when the triangle's extent is below 2^15 sub-pixels
// (128 pixels) along x and y and its doubled area below 2^24 (256 pixels):
// the triangles of meshes, where setup's cost per pixel is the largest.
// Larger ones, and those a plane cuts, are left to the reference.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "pipeline/project.hpp"
#include "pipeline/setup.hpp"
#include "pipeline/vertex.hpp"
#include "raster/types.hpp"

namespace raster::pipeline {

// What the lanes read of one draw (assemble.hpp's DrawContext has it all).
struct LaneDraw {
    std::span<const ClipVertex> vertices;
    std::span<const ProjectedVertex> projected;
    Viewport viewport;
    Cull cull;
    Shading shading;
    std::uint32_t draw;  // DrawRecord index stored in each SetupTriangle
};

// Up to `size` consecutive input triangles, as the lanes left them.
struct SetupGroup {
    static constexpr int size = 16;
    // Bit k: input triangle k is set up in triangles[k], or was rejected as
    // the reference rejects it (facing, zero area, no pixel center, a vertex
    // without a window position or not finite, outside a frustum plane).
    // The others are the reference path's: clipped, or past the lanes' range.
    std::uint32_t set_up, rejected;
    // Bit k: set-up triangle k is front-facing, wound (a, c, b).
    std::uint32_t front;
    // Flat shading: the point triangle k is lit at, its centroid and unit
    // face normal (from the corners in input order, as assemble.cpp's
    // flat_point computes them).
    glm::vec3 world[size], normal[size];
};

// A draw's vertices are gathered by 32-bit word offsets: at most this many.
inline constexpr std::size_t max_lane_vertices = 0x7fffffff / (sizeof(ClipVertex) / sizeof(float));

// Culls and sets up input triangles [0, count) of `indices` (three each,
// checked against the vertex count), count <= SetupGroup::size. The draw
// has vertex normals or is flat-shaded (no face-normal corners) and at most
// max_lane_vertices vertices. The set-up triangles go to `to` (room for
// SetupGroup::size) in input order without gaps, so that `to` can be a
// chunk's list itself (assemble.cpp): input triangle k's at
// to[std::popcount(set_up & ((1u << k) - 1))], with the attributes but flat
// shading's color (assembly lights `world`, `normal` for it); a surface
// draw's and the outputs' (setup_surface_outputs) are assembly's.
using SetupGroupLanes = void (*)(const LaneDraw& draw, const std::uint32_t* indices, int count, SetupGroup& out,
                                 SetupTriangle* to);

}  // namespace raster::pipeline
