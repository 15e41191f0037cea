#include <cmath>
#include <string>

#include "raster/error.hpp"
#include "raster/limits.hpp"
#include "raster/types.hpp"

namespace raster {
namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

const char* name(LightType type) {
    switch (type) {
        case LightType::ambient: return "an ambient";
        case LightType::directional: return "a directional";
        case LightType::point: return "a point";
        case LightType::spot: return "a spot";
    }
    return "a";
}

}  // namespace

void check_lights(std::span<const Light> lights) {
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& light = lights[i];
        const auto fail = [&](const std::string& message) {
            throw Error("lights[" + std::to_string(i) + "]: " + name(light.type) + " light " + message);
        };
        if (!finite(light.ambient) || !finite(light.diffuse) || !finite(light.specular))
            fail("has a color that is not finite");
        if (light.type == LightType::ambient) continue;
        if (light.diffuse == glm::vec3(0.0f) && light.specular == glm::vec3(0.0f) && light.ambient == glm::vec3(0.0f))
            fail(
                "has neither diffuse nor specular nor ambient color, so it adds nothing; expected a color "
                "(raster::with_color sets diffuse and specular)");
        if ((light.type == LightType::directional || light.type == LightType::spot) &&
            (light.direction == glm::vec3(0.0f) || !finite(light.direction)))
            fail("has a zero or non-finite direction");
        const ShadowMapping& shadow = light.shadow;
        if (!shadow.enabled) continue;
        if (light.type != LightType::directional && light.type != LightType::spot)
            fail("has a shadow; expected one on directional and spot lights only");
        if (shadow.resolution < 1 || shadow.resolution > max_shadow_resolution)
            fail("has shadow.resolution " + std::to_string(shadow.resolution) + ", expected 1 to " +
                 std::to_string(max_shadow_resolution));
        if (!(shadow.bias >= 0.0f && std::isfinite(shadow.bias)))
            fail("has shadow.bias " + std::to_string(shadow.bias) + ", expected a finite number >= 0");
        if (shadow.pcf != 1 && shadow.pcf != 3 && shadow.pcf != 5)
            fail("has shadow.pcf " + std::to_string(shadow.pcf) + ", expected 1, 3 or 5");
    }
}

}  // namespace raster
