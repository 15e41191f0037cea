// Model, view and projection matrices (camera and object transforms).
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include "raster/types.hpp"

namespace raster {

glm::mat4 Camera::view() const { return glm::lookAt(eye, target, up); }

// OpenGL's symmetric frustum (gluPerspective): clip z in [-w, w].
glm::mat4 Camera::projection(float aspect) const {
    return glm::perspective(glm::radians(fov_y_deg), aspect, near_plane, far_plane);
}

// Scale first, then rotate, then translate: M = T R S.
glm::mat4 Transform::matrix() const {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), translate);
    if (rotate_deg != 0.0f) m = glm::rotate(m, glm::radians(rotate_deg), rotate_axis);
    return glm::scale(m, scale);
}

}  // namespace raster
