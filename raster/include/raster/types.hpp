// Value types the renderer consumes: meshes, materials, lights, camera and
// render options. They mirror the scene format (docs/scene-format.md) one to
// one, so a scene file maps onto them without interpretation.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace raster {

// An indexed triangle list. `normals` is either empty (the renderer then uses
// face normals for every shading mode) or has one unit normal per position.
// Every index must be < positions.size(); Renderer::draw checks this.
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<std::uint32_t> indices;  // three per triangle

    std::size_t triangle_count() const { return indices.size() / 3; }
};

// Phong material, linear RGB. Defaults are the scene format's.
struct Material {
    glm::vec3 ambient{0.2f};
    glm::vec3 diffuse{0.8f};
    glm::vec3 specular{0.0f};
    glm::vec3 emission{0.0f};
    float shininess = 32.0f;
};

enum class LightType : std::uint8_t { ambient, directional, point, spot };

// One light of the lighting equation (docs/scene-format.md, "The lighting
// equation"). An ambient light uses only `ambient` (its color); the others use
// all three color terms, scaled by attenuation and spot factor.
struct Light {
    LightType type = LightType::ambient;
    glm::vec3 position{0.0f};   // point, spot
    glm::vec3 direction{0.0f, -1.0f, 0.0f};  // directional, spot: the way light travels
    glm::vec3 ambient{0.0f};
    glm::vec3 diffuse{0.0f};
    glm::vec3 specular{0.0f};
    glm::vec3 attenuation{1.0f, 0.0f, 0.0f};  // point, spot: 1 / (a + b d + c d^2)
    float cutoff_deg = 180.0f;                // spot: half-angle of the cone
    float exponent = 0.0f;                    // spot: falloff exponent
};

// Look-at camera with a symmetric perspective projection (OpenGL clip space).
struct Camera {
    glm::vec3 eye{0.0f, 0.0f, 3.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fov_y_deg = 45.0f;
    float near_plane = 0.1f;
    float far_plane = 100.0f;

    glm::mat4 view() const;
    glm::mat4 projection(float aspect) const;
};

enum class Shading : std::uint8_t { flat, gouraud, phong };
enum class Reflection : std::uint8_t { phong, blinn_phong, lambert };
enum class Cull : std::uint8_t { back, front, none };

struct RenderOptions {
    Shading shading = Shading::phong;
    Reflection reflection = Reflection::phong;
    bool two_sided = false;
    Cull cull = Cull::back;
    bool srgb = false;
};

// Scale, then rotate `rotate_deg` degrees about `rotate_axis`, then translate.
struct Transform {
    glm::vec3 scale{1.0f};
    glm::vec3 rotate_axis{0.0f, 1.0f, 0.0f};
    float rotate_deg = 0.0f;
    glm::vec3 translate{0.0f};

    glm::mat4 matrix() const;
};

}  // namespace raster
