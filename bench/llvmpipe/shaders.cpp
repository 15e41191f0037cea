#include "shaders.hpp"

namespace raster::llvmpipe {

namespace {

// Constants first (GLSL wants #version on the first line), then the code.
std::string prelude(const RenderOptions& o) {
    std::string s = "#version 330 core\n";
    s += "#define MAX_LIGHTS " + std::to_string(max_lights) + "\n";
    s += "#define SHADING " + std::to_string(int(o.shading)) + "\n";
    s += "#define REFLECTION " + std::to_string(int(o.reflection)) + "\n";
    s += "#define TWO_SIDED " + std::string(o.two_sided ? "1" : "0") + "\n";
    s += "#define SRGB " + std::string(o.srgb ? "1" : "0") + "\n";
    // The enumerators of raster::Shading and raster::Reflection.
    s += "#define FLAT 0\n#define GOURAUD 1\n#define PHONG 2\n";
    s += "#define REFLECT_PHONG 0\n#define REFLECT_BLINN 1\n#define REFLECT_LAMBERT 2\n";
    return s;
}

// The lighting equation of docs/scene-format.md, from the spec's text: the
// material and light colors are multiplied here, per light, rather than folded
// ahead of time as the CPU renderer does.
constexpr const char* lighting_glsl = R"(
struct Light {
    int type;          // raster::LightType: 0 ambient, 1 directional, 2 point, 3 spot
    vec3 position;
    vec3 direction;    // the way the light travels
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    vec3 attenuation;  // 1 / (a + b d + c d^2)
    float cos_cutoff;  // cosine of the spot's half-angle
    float exponent;
};
uniform Light u_lights[MAX_LIGHTS];
uniform int u_light_count;
uniform vec3 u_eye;
uniform vec3 u_ka;
uniform vec3 u_kd;
uniform vec3 u_ks;
uniform vec3 u_ke;
uniform float u_shininess;

// GLSL leaves pow(0, 0) undefined; the scene format, like C, means 1.
float power(float x, float y) { return y == 0.0 ? 1.0 : pow(x, y); }

// Unclamped color of surface point p with unit normal n.
vec3 light_surface(vec3 p, vec3 n) {
    vec3 v = normalize(u_eye - p);
    vec3 color = u_ke;
    for (int i = 0; i < u_light_count; ++i) {
        Light light = u_lights[i];
        if (light.type == 0) {
            color += u_ka * light.ambient;
            continue;
        }
        vec3 l;
        float scale = 1.0;
        if (light.type == 1) {
            l = -normalize(light.direction);
        } else {
            vec3 to_light = light.position - p;
            float d = length(to_light);
            l = to_light / d;
            scale = 1.0 / (light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d);
            if (light.type == 3) {
                float cos_angle = dot(-l, normalize(light.direction));
                scale *= cos_angle >= light.cos_cutoff ? power(max(cos_angle, 0.0), light.exponent) : 0.0;
            }
        }
        float n_dot_l = dot(n, l);
        vec3 nn = n;
#if TWO_SIDED
        // Two-sided: the normal turns toward the light for both terms.
        if (n_dot_l < 0.0) {
            nn = -n;
            n_dot_l = -n_dot_l;
        }
#endif
        vec3 term = u_ka * light.ambient + u_kd * light.diffuse * max(n_dot_l, 0.0);
#if REFLECTION != REFLECT_LAMBERT
        if (n_dot_l > 0.0) {
#if REFLECTION == REFLECT_PHONG
            float base = max(dot(reflect(-l, nn), v), 0.0);
#else
            float base = max(dot(nn, normalize(l + v)), 0.0);
#endif
            term += u_ks * light.specular * power(base, u_shininess);
        }
#endif
        color += scale * term;
    }
    return color;
}
)";

// Flat meshes arrive de-indexed: every corner carries its triangle's world
// face normal and centroid. Meshes without normals arrive the same way with
// the face normal as every corner's normal and u_normal_matrix the identity.
constexpr const char* vertex_glsl = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_centroid;
uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
#if SHADING == FLAT
flat out vec3 v_color;
#elif SHADING == GOURAUD
out vec3 v_color;
#else
out vec3 v_world;
out vec3 v_normal;
#endif

void main() {
    gl_Position = u_mvp * vec4(a_position, 1.0);
#if SHADING == FLAT
    v_color = clamp(light_surface(a_centroid, a_normal), 0.0, 1.0);
#else
    vec3 world = (u_model * vec4(a_position, 1.0)).xyz;
    vec3 normal = normalize(u_normal_matrix * a_normal);
#if SHADING == GOURAUD
    v_color = clamp(light_surface(world, normal), 0.0, 1.0);
#else
    v_world = world;
    v_normal = normal;
#endif
#endif
}
)";

constexpr const char* fragment_glsl = R"(
#if SHADING == PHONG
in vec3 v_world;
in vec3 v_normal;
#elif SHADING == FLAT
flat in vec3 v_color;
#else
in vec3 v_color;
#endif
out vec4 frag_color;

void main() {
#if SHADING == PHONG
    vec3 color = clamp(light_surface(v_world, normalize(v_normal)), 0.0, 1.0);
#else
    vec3 color = v_color;
#endif
#if SRGB
    // IEC 61966-2-1, exactly: the framebuffer itself stays linear RGBA8.
    color = mix(1.055 * pow(color, vec3(1.0 / 2.4)) - 0.055, color * 12.92, lessThanEqual(color, vec3(0.0031308)));
#endif
    frag_color = vec4(color, 1.0);
}
)";

}  // namespace

std::string vertex_shader_source(const RenderOptions& options) {
    return prelude(options) + lighting_glsl + vertex_glsl;
}

std::string fragment_shader_source(const RenderOptions& options) {
    return prelude(options) + lighting_glsl + fragment_glsl;
}

}  // namespace raster::llvmpipe
