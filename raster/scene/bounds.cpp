#include "raster/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include "raster/error.hpp"

namespace raster {
namespace {

glm::vec3 transformed(const glm::mat4& model, const glm::vec3& p) { return glm::vec3(model * glm::vec4(p, 1.0f)); }

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

Box bounding_box(const MeshView& mesh, const glm::mat4& model) {
    if (mesh.positions.empty()) throw Error("bounding_box: the mesh has no positions");
    Box box{transformed(model, mesh.positions.front()), transformed(model, mesh.positions.front())};
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3 p = transformed(model, mesh.positions[i]);
        if (!finite(p)) throw Error("bounding_box: position " + std::to_string(i) + " is not finite");
        box.min = glm::min(box.min, p);
        box.max = glm::max(box.max, p);
    }
    return box;
}

Sphere bounding_sphere(const MeshView& mesh, const glm::mat4& model) {
    const glm::vec3 center = bounding_box(mesh, model).center();
    float radius_squared = 0.0f;
    for (const glm::vec3& p : mesh.positions) {
        const glm::vec3 d = transformed(model, p) - center;
        radius_squared = std::max(radius_squared, glm::dot(d, d));
    }
    return {center, std::sqrt(radius_squared)};
}

glm::mat4 fit_box(const Box& box, float longest_side) {
    const glm::vec3 size = box.size();
    const float longest = std::max({size.x, size.y, size.z});
    if (!(longest > 0.0f) || !std::isfinite(longest)) throw Error("fit_box: the box has zero size");
    if (!(longest_side > 0.0f) || !std::isfinite(longest_side))
        throw Error("fit_box: longest_side is " + std::to_string(longest_side) + ", expected a number > 0");
    const float scale = longest_side / longest;
    return glm::translate(glm::scale(glm::mat4(1.0f), glm::vec3(scale)), -box.center());
}

Camera frame_sphere(const Sphere& sphere, int width, int height, const glm::vec3& direction, float fov_y_deg) {
    if (!(sphere.radius > 0.0f) || !std::isfinite(sphere.radius) || !finite(sphere.center))
        throw Error("frame_sphere: expected a finite sphere of radius > 0, got radius " +
                    std::to_string(sphere.radius));
    if (direction == glm::vec3(0.0f) || !finite(direction)) throw Error("frame_sphere: the direction is zero");
    if (width <= 0 || height <= 0)
        throw Error("frame_sphere: the image is " + std::to_string(width) + "x" + std::to_string(height) +
                    ", expected both sides > 0");
    if (!(fov_y_deg > 0.0f && fov_y_deg < 180.0f))
        throw Error("frame_sphere: fov_y_deg is " + std::to_string(fov_y_deg) + ", expected 0 < fov_y_deg < 180");
    // The sphere touches the narrower field of view's edges: its tangent
    // lines from the eye make the half angle with the view axis.
    const double half_y = glm::radians(double(fov_y_deg)) / 2.0;
    const double half_x = std::atan(std::tan(half_y) * double(width) / double(height));
    const double distance = double(sphere.radius) / std::sin(std::min(half_x, half_y));
    const glm::vec3 forward = glm::normalize(direction);
    Camera camera;
    camera.target = sphere.center;
    camera.eye = sphere.center - forward * float(distance);
    camera.up = std::abs(forward.y) > 0.999f ? glm::vec3(0.0f, 0.0f, -1.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    camera.fov_y_deg = fov_y_deg;
    // A little slack either side, so that float rounding clips nothing.
    camera.near_plane = float((distance - double(sphere.radius)) * 0.99);
    camera.far_plane = float((distance + double(sphere.radius)) * 1.01);
    return camera;
}

}  // namespace raster
