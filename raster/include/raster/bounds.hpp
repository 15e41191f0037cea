// A mesh's bounds, and framing them: an axis-aligned box and a sphere that
// hold every position, a model matrix that brings a box to a standard size,
// and a look-at camera that sees a whole sphere. For meshes of unknown size
// (a user's OBJ file): fit them, then draw them with a fixed camera, or frame
// them as they are.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "raster/export.hpp"
#include "raster/types.hpp"

namespace raster {

struct Box {
    glm::vec3 min{0.0f};
    glm::vec3 max{0.0f};

    glm::vec3 center() const { return (min + max) * 0.5f; }
    glm::vec3 size() const { return max - min; }
};

struct Sphere {
    glm::vec3 center{0.0f};
    float radius = 0.0f;
};

// The smallest axis-aligned box holding every position of `mesh` after
// `model` (its indices are not looked at: an unused position counts too).
// Throws raster::Error for a mesh without positions or with a non-finite
// position.
RASTER_API Box bounding_box(const MeshView& mesh, const glm::mat4& model = glm::mat4(1.0f));

// A sphere holding every position of `mesh` after `model`: centered on the
// bounding box's center, as large as the farthest position from it (at most
// sqrt(3) times the smallest sphere's radius, and exact for a box or a
// sphere centered on its bounds). Throws as bounding_box does.
RASTER_API Sphere bounding_sphere(const MeshView& mesh, const glm::mat4& model = glm::mat4(1.0f));

// The model matrix (a uniform scale after a translation) that maps `box` to
// one centered on the origin whose longest side is `longest_side`. Throws
// raster::Error for a box of zero size or a longest_side not > 0.
RASTER_API glm::mat4 fit_box(const Box& box, float longest_side = 2.0f);

// A look-at camera, looking along `direction` (any non-zero length), that
// sees all of `sphere` in a width x height image with the vertical field of
// view `fov_y_deg`: its eye is as far from the center as the narrower of the
// two fields of view needs, `up` is +Y (or -Z looking along Y), and the near
// and far planes bracket the sphere. Throws raster::Error for a sphere whose
// radius is not > 0 and finite, a zero direction, a size not > 0 or a field
// of view outside (0, 180).
RASTER_API Camera frame_sphere(const Sphere& sphere, int width, int height,
                               const glm::vec3& direction = {0.0f, 0.0f, -1.0f}, float fov_y_deg = 45.0f);

}  // namespace raster
