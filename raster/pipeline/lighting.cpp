#include "pipeline/lighting.hpp"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace raster::pipeline {

ShadeParams make_shade_params(const Material& material, std::span<const Light> lights,
                              const glm::vec3& eye, const RenderOptions& options,
                              std::vector<ShadeLight>& storage) {
    ShadeParams sp;
    sp.base = material.emission;
    sp.eye = eye;
    sp.shininess = material.shininess;
    sp.specular_floor = material.shininess > 0.0f ? std::exp2(-24.0f / material.shininess) : -1.0f;
    sp.reflection = options.reflection;
    sp.two_sided = options.two_sided;
    const std::size_t first = storage.size();
    const bool specular = options.reflection != Reflection::lambert;
    for (const Light& light : lights) {
        if (light.type == LightType::ambient) {
            sp.base += material.ambient * light.ambient;
            continue;
        }
        ShadeLight s;
        s.type = light.type;
        s.position = light.position;
        s.to_light = -glm::normalize(light.direction);
        s.spot_direction = glm::normalize(light.direction);
        s.ka = material.ambient * light.ambient;
        s.kd = material.diffuse * light.diffuse;
        s.ks = material.specular * light.specular;
        s.attenuation = light.attenuation;
        s.cos_cutoff = std::cos(glm::radians(light.cutoff_deg));
        s.exponent = light.exponent;
        s.has_ambient = s.ka != glm::vec3(0.0f);
        s.has_specular = specular && s.ks != glm::vec3(0.0f);
        storage.push_back(s);
    }
    sp.lights = std::span<const ShadeLight>(storage.data() + first, storage.size() - first);
    return sp;
}

}  // namespace raster::pipeline
