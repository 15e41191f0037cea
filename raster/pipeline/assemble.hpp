// The front end's per-triangle driver (stages 1-3 after the vertex
// transform): primitive assembly from the index list, face normals for meshes
// without vertex normals, clipping, fan triangulation of clipped polygons and
// setup. It works on a range of one draw's triangles and touches only its
// arguments, so ranges of one draw run on any workers at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "pipeline/bin.hpp"
#include "pipeline/clip.hpp"
#include "pipeline/lighting.hpp"
#include "pipeline/project.hpp"
#include "pipeline/setup.hpp"
#include "pipeline/setup_lanes.hpp"
#include "pipeline/setup_list.hpp"
#include "pipeline/vertex.hpp"
#include "raster/types.hpp"

namespace raster::pipeline {

// What assembly needs of one draw; everything referred to outlives the
// draw's front end (the renderer keeps a copy of a deferred draw's indices).
struct DrawContext {
    std::span<const std::uint32_t> indices;      // three per triangle, into vertices
    bool has_normals;                            // the mesh has vertex normals
    std::span<const ClipVertex> vertices;        // the mesh's positions transformed
    std::span<const ProjectedVertex> projected;  // vertices projected
    const ShadeParams* shade;
    std::span<const ShadeLight> lights;  // the draw's own (ShadeParams::lights_in)
    RenderOptions options;
    Viewport viewport;
    GuardBand guard;
    std::uint32_t draw;  // DrawRecord index stored in each SetupTriangle
    // Lights flat-shaded triangles' points (Backend::light_vertices).
    LightVertices light = light_vertices;
    // Culls and sets up groups of triangles over lanes where the draw allows
    // it (Backend::setup_group); null: one at a time, the reference.
    SetupGroupLanes setup_group = nullptr;
    // A surface draw's (DrawRecord::surface) surface attributes, one per
    // vertex; empty for every other draw.
    std::span<const VertexSurface> surface = {};
    // The frame has triangle ids or normals: each triangle gets an OutputSetup.
    bool outputs = false;
};

// Largest number of set-up triangles one input triangle can become: a
// polygon clipped to max_clipped_vertices corners, as a fan.
inline constexpr std::size_t max_triangles_per_input = max_clipped_vertices - 2;

// Assembles, clips and sets up triangles [first, last) of the draw,
// appending the survivors to `out` in submission order (at most
// max_triangles_per_input each) and adding each to `bins` (which indexes
// `out`), and counting into `stats` (every field but pixels_shaded). A
// surface draw's triangles have their SurfaceSetup at their index of `out`
// in `surfaces` (grown to it; the entries of other draws' triangles are left
// as they are), and with draw.outputs its OutputSetup in `outputs` the same
// way. Indices must already be checked against the vertex count.
// Publishes `out` (setup_list.hpp) before it returns.
void assemble_triangles(const DrawContext& draw, std::size_t first, std::size_t last, SetupList& out, Bins& bins,
                        std::vector<SurfaceSetup>& surfaces, std::vector<OutputSetup>& outputs, FrameStats& stats);

}  // namespace raster::pipeline
