#include "pipeline/lighting.hpp"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "simd/scalar.hpp"
#include "pipeline/vertex.hpp"

namespace raster::pipeline {

PowerTerm make_power_term(float exponent) {
    PowerTerm p{.exponent = exponent, .floor = -1.0f, .integer = -1};
    if (exponent > 0.0f) p.floor = std::exp2(-24.0f / exponent);
    // powi's error bound, (e - 1) 2^-24, stays within pow's up to e = 256.
    if (exponent >= 0.0f && exponent <= 256.0f && exponent == std::floor(exponent)) p.integer = int(exponent);
    return p;
}

ShadeParams make_shade_params(const Material& material, std::span<const Light> lights, const glm::vec3& eye,
                              const RenderOptions& options, std::vector<ShadeLight>& storage,
                              std::span<const ShadowLookup* const> shadows) {
    ShadeParams sp;
    sp.base = material.emission;
    sp.emission = material.emission;
    sp.eye = eye;
    sp.specular = make_power_term(material.shininess);
    sp.reflection = options.reflection;
    sp.two_sided = options.two_sided;
    const std::size_t first = storage.size();
    const bool specular = options.reflection != Reflection::lambert;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& light = lights[i];
        if (light.type == LightType::ambient) {
            sp.base += material.ambient * light.ambient;
            sp.ambient += material.ambient * light.ambient;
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
        s.spot = make_power_term(light.exponent);
        s.has_ambient = s.ka != glm::vec3(0.0f);
        s.has_specular = specular && s.ks != glm::vec3(0.0f);
        if (i < shadows.size()) s.shadow = shadows[i];
        storage.push_back(s);
    }
    sp.first_light = std::uint32_t(first);
    sp.light_count = std::uint32_t(storage.size() - first);
    return sp;
}

glm::vec3 light_point(const ShadeParams& shade, std::span<const ShadeLight> lights, const glm::vec3& position,
                      const glm::vec3& normal) {
    using F = simd::vfloat<1>;
    const V3<F> p = splat<F>(position);
    const V3<F> n = splat<F>(normal);
    const V3<F> v = normalize(splat<F>(shade.eye) - p);
    const V3<F> c = evaluate_lighting<1>(shade, lights, p, n, v);
    return {saturate(c.x).v, saturate(c.y).v, saturate(c.z).v};
}

LitParts light_point_parts(const ShadeParams& shade, std::span<const ShadeLight> lights, const glm::vec3& position,
                           const glm::vec3& normal) {
    using F = simd::vfloat<1>;
    const V3<F> p = splat<F>(position);
    const V3<F> n = splat<F>(normal);
    const V3<F> v = normalize(splat<F>(shade.eye) - p);
    V3<F> s;
    const V3<F> c = evaluate_lighting<1, true>(shade, lights, p, n, v, simd::vbool<1>(true), &s);
    return {{saturate(c.x).v, saturate(c.y).v, saturate(c.z).v}, {saturate(s.x).v, saturate(s.y).v, saturate(s.z).v}};
}

void light_vertices(const ShadeParams& shade, std::span<const ShadeLight> lights, std::span<ClipVertex> vertices,
                    std::span<glm::vec3> specular) {
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        ClipVertex& v = vertices[i];
        if (specular.empty()) {
            v.color = light_point(shade, lights, v.world, v.normal);
            continue;
        }
        const LitParts parts = light_point_parts(shade, lights, v.world, v.normal);
        v.color = parts.diffuse;
        specular[i] = parts.specular;
    }
}

}  // namespace raster::pipeline
