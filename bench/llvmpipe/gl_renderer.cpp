#include "gl_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

// libOSMesa exports the GL entry points itself (gallium's OSMesa carries its
// own dispatch), so the prototypes from glext.h link directly against it.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <glm/geometric.hpp>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

#include "raster/bounds.hpp"
#include "raster/error.hpp"
#include "shaders.hpp"

namespace raster::llvmpipe {

namespace {

// One vertex array object: either the mesh as indexed (positions, normals,
// indices; shared by every object drawing that mesh) or de-indexed for one
// object (corner positions, per-corner world normals and, for flat shading,
// world centroids). Texture coordinates and vertex colors where the mesh has
// them; else attributes 3 and 4 keep their constant values, (0, 0) and white.
struct GpuMesh {
    GLuint vao = 0;
    GLuint buffers[6] = {};  // positions, normals, centroids, indices, uvs, colors
    GLsizei count = 0;       // indices or corners to draw
    bool indexed = false;
    bool world_normals = false;  // normals already in world space (u_normal_matrix = I)
};

// Locations of the uniforms set once per object per frame.
struct ObjectUniforms {
    GLint mvp, model, normal_matrix, ka, kd, ks, ke, shininess, alpha, alpha_cutoff;
};

// One compiled kind of draw: the untextured program, or a surface draw's
// with its features (shaders.hpp).
struct Program {
    GLuint id = 0;
    ObjectUniforms uniforms{};
};

// The surface maps' texture units, after the shadow maps': diffuse,
// specular, emission, alpha.
constexpr int map_count = 4;

struct DrawItem {
    const GpuMesh* mesh;
    const Program* program;
    glm::mat4 model;
    glm::mat3 normal_matrix;
    Material material;
    float alpha = 1.0f, alpha_cutoff = 0.5f;
    GLuint maps[map_count] = {};  // texture names, 0 for none
    bool double_sided = false;    // drawn without culling (glTF doubleSided)
    bool blend = false;
};

// A shadowed light's map (docs/scene-format.md, "Shadows"): linear depth
// in an R32F texture over a 32-bit float depth buffer, drawn in the light's
// frame with y negated, so GL's row 0 is the map's top row (t = 0) and
// texelFetch(s, t) reads texel (s, t) as the contract numbers it.
struct ShadowTarget {
    GLuint fbo = 0, texture = 0, depth = 0;
    int size = 1;
    glm::mat4 view{1.0f}, clip{1.0f};  // world to the light's eye space; to its (y-negated) clip space
    float near = 0.0f, far = 1.0f;
};

float srgb_encode(float c) { return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f; }

[[noreturn]] void fail(const std::string& what) { throw Error("llvmpipe reference: " + what); }

// Throws with GL's info log if a shader did not compile or a program did not
// link (`get` and `get_log` are the glGetShader* or glGetProgram* pair).
void check_status(GLuint object, GLenum status, decltype(&glGetShaderiv) get, decltype(&glGetShaderInfoLog) get_log,
                  const std::string& what) {
    GLint ok = GL_FALSE;
    get(object, status, &ok);
    if (ok == GL_TRUE) return;
    char log[4096] = {};
    get_log(object, sizeof log, nullptr, log);
    fail(what + ": " + log);
}

GLuint compile(GLenum stage, const std::string& source) {
    const GLuint shader = glCreateShader(stage);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    check_status(shader, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog,
                 stage == GL_VERTEX_SHADER ? "vertex shader" : "fragment shader");
    return shader;
}

// A Texture's levels as 8-bit sRGB-encoded RGBA (alpha linear), what
// GL_SRGB8_ALPHA8 stores; level 0 is the image file's own bytes again.
std::vector<std::uint8_t> srgb8_texels(const TextureLevel& level) {
    std::vector<std::uint8_t> out(4 * level.texels.size());
    const auto byte = [](float c) { return std::uint8_t(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); };
    for (std::size_t i = 0; i < level.texels.size(); ++i) {
        const glm::vec4& t = level.texels[i];
        out[4 * i] = byte(srgb_encode(std::clamp(t.r, 0.0f, 1.0f)));
        out[4 * i + 1] = byte(srgb_encode(std::clamp(t.g, 0.0f, 1.0f)));
        out[4 * i + 2] = byte(srgb_encode(std::clamp(t.b, 0.0f, 1.0f)));
        out[4 * i + 3] = byte(t.a);
    }
    return out;
}

GLint wrap_mode(TextureWrap wrap) {
    switch (wrap) {
        case TextureWrap::repeat: return GL_REPEAT;
        case TextureWrap::clamp: return GL_CLAMP_TO_EDGE;
        case TextureWrap::mirror: return GL_MIRRORED_REPEAT;
    }
    return GL_REPEAT;
}

template <class Array>  // a vector or a span
GLuint upload(GLenum target, const Array& data) {
    GLuint buffer = 0;
    glGenBuffers(1, &buffer);
    glBindBuffer(target, buffer);
    glBufferData(target, GLsizeiptr(data.size() * sizeof(data[0])), data.data(), GL_STATIC_DRAW);
    return buffer;
}

void attribute(GLuint location, GLuint buffer, GLint components = 3) {
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, nullptr);
}

// A mesh's texture coordinates and colors, where it has them, as attributes 3 and 4.
template <class Uvs, class Colors>
void surface_attributes(GpuMesh& m, const Uvs& uvs, const Colors& colors) {
    if (!uvs.empty()) {
        m.buffers[4] = upload(GL_ARRAY_BUFFER, uvs);
        attribute(3, m.buffers[4], 2);
    }
    if (!colors.empty()) {
        m.buffers[5] = upload(GL_ARRAY_BUFFER, colors);
        attribute(4, m.buffers[5], 4);
    }
}

}  // namespace

struct GlRenderer::Impl {
    OSMesaContext context = nullptr;
    unsigned char osmesa_buffer[4] = {};  // the context's 1x1 window; drawing goes to fbo
    GLuint fbo = 0, color_rb = 0, depth_rb = 0;
    // Multisampled: the single-sample framebuffer `fbo` is resolved into.
    GLuint resolve_fbo = 0, resolve_rb = 0;
    int width = 0, height = 0, samples = 1;
    WindowOrigin origin = WindowOrigin::top;
    glm::mat4 view_projection{1.0f};
    // By features; the untextured program is SurfaceFeatures{}. std::map, so
    // a DrawItem's pointer stays valid as programs are added.
    std::map<SurfaceFeatures, Program> programs;
    std::map<const Texture*, GLuint> textures;
    int map_unit = 0;  // the first surface map's texture unit
    // sRGB scenes with blended parts, or multisampled with surface draws,
    // draw into an SRGB8_ALPHA8 target with GL_FRAMEBUFFER_SRGB, so that GL
    // blends and resolves in linear space and encodes, as Raster does; the
    // shaders then leave the encoding to it. Other sRGB scenes encode in
    // the shader, exactly, and resolve the encoded samples.
    bool srgb_target = false;
    std::vector<std::unique_ptr<GpuMesh>> meshes;
    std::vector<DrawItem> items;
    std::vector<ShadowTarget> shadows;
    GLuint depth_program = 0;
    GLint depth_mvp = -1, depth_model_view = -1, depth_near = -1, depth_far = -1;
    glm::vec3 clear_color{0.0f};
    Cull cull = Cull::back;

    Impl() = default;
    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;
    // Here rather than in ~GlRenderer, so a constructor that throws halfway
    // still releases the context.
    ~Impl();

    void create_context();
    void create_framebuffer();
    const Program& program(const Scene& scene, const SurfaceFeatures& features);
    GLuint texture(const Texture& texture);
    void create_shadows(const Scene& scene);
    void draw_shadow_maps();
    void set_cull() const;
    const GpuMesh* indexed_mesh(const MeshView& mesh);
    const GpuMesh* deindexed_mesh(const MeshView& mesh, const glm::mat4& model, bool flat);
};

GlRenderer::Impl::~Impl() {
    if (!context) return;
    for (const auto& m : meshes) {
        glDeleteVertexArrays(1, &m->vao);
        glDeleteBuffers(6, m->buffers);  // zero names are ignored
    }
    for (const auto& [features, p] : programs) glDeleteProgram(p.id);
    for (const auto& [source, name] : textures) glDeleteTextures(1, &name);
    glDeleteProgram(depth_program);
    for (const ShadowTarget& t : shadows) {
        glDeleteFramebuffers(1, &t.fbo);
        glDeleteTextures(1, &t.texture);
        glDeleteRenderbuffers(1, &t.depth);
    }
    glDeleteFramebuffers(1, &fbo);
    glDeleteFramebuffers(1, &resolve_fbo);
    glDeleteRenderbuffers(1, &resolve_rb);
    glDeleteRenderbuffers(1, &color_rb);
    glDeleteRenderbuffers(1, &depth_rb);
    OSMesaDestroyContext(context);
}

void GlRenderer::Impl::create_context() {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_ACCUM_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context) fail("OSMesa could not create an OpenGL 3.3 core profile context");
    if (!OSMesaMakeCurrent(context, osmesa_buffer, GL_UNSIGNED_BYTE, 1, 1)) fail("OSMesaMakeCurrent failed");
}

void GlRenderer::Impl::create_framebuffer() {
    // RGBA8 color (linear, as OpenGL's default framebuffer) and 32-bit float
    // depth, the formats of raster::Framebuffer; with `samples` per pixel
    // when multisampled, resolved (glBlitFramebuffer) into an RGBA8 one.
    const auto storage = [&](GLenum format) {
        if (samples > 1) glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
        else glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    };
    const GLenum color_format = srgb_target ? GL_SRGB8_ALPHA8 : GL_RGBA8;
    glGenRenderbuffers(1, &color_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, color_rb);
    storage(color_format);
    glGenRenderbuffers(1, &depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
    storage(GL_DEPTH_COMPONENT32F);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        fail("the " + std::to_string(width) + "x" + std::to_string(height) + " RGBA8 + DEPTH32F framebuffer at " +
             std::to_string(samples) + " samples is incomplete");
    if (samples == 1) return;
    glGenRenderbuffers(1, &resolve_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, color_format, width, height);
    glGenFramebuffers(1, &resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        fail("the " + std::to_string(width) + "x" + std::to_string(height) + " resolve framebuffer is incomplete");
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
}

const Program& GlRenderer::Impl::program(const Scene& scene, const SurfaceFeatures& features) {
    if (const auto found = programs.find(features); found != programs.end()) return found->second;
    RenderOptions options = scene.render;
    if (srgb_target) options.srgb = false;
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex_shader_source(options, scene.lights, features));
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment_shader_source(options, scene.lights, features));
    const GLuint program = glCreateProgram();
    Program& out = programs[features];
    out.id = program;
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    check_status(program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, "program link");
    glUseProgram(program);
    auto at = [program](const std::string& name) { return glGetUniformLocation(program, name.c_str()); };
    out.uniforms = {at("u_mvp"), at("u_model"), at("u_normal_matrix"), at("u_ka"),    at("u_kd"),
                    at("u_ks"),  at("u_ke"),    at("u_shininess"),     at("u_alpha"), at("u_alpha_cutoff")};
    const char* samplers[map_count] = {"u_diffuse_map", "u_specular_map", "u_emission_map", "u_alpha_map"};
    for (int k = 0; k < map_count; ++k) glUniform1i(at(samplers[k]), map_unit + k);

    const glm::vec3 eye = scene.camera.position();
    glUniform3f(at("u_eye"), eye.x, eye.y, eye.z);
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const Light& light = scene.lights[i];
        const std::string prefix = "u_lights[" + std::to_string(i) + "].";
        auto vec3 = [&](const char* field, const glm::vec3& v) {
            glUniform3fv(at(prefix + field), 1, glm::value_ptr(v));
        };
        vec3("position", light.position);
        vec3("direction", light.direction);
        vec3("ambient", light.ambient);
        vec3("diffuse", light.diffuse);
        vec3("specular", light.specular);
        vec3("attenuation", light.attenuation);
        // The cosine is taken here, in float as the scene format's reader
        // would, so a pixel on the cone's edge is not decided by GLSL's cos().
        glUniform1f(at(prefix + "cos_cutoff"), std::cos(glm::radians(light.cutoff_deg)));
        glUniform1f(at(prefix + "exponent"), light.exponent);
    }
    return out;
}

// The texture on unit map_unit, uploaded once per Texture: the levels Raster
// built (all of them for trilinear, its chain in linear space, which
// glGenerateMipmap would not reproduce exactly), sRGB ones as GL_SRGB8_ALPHA8
// (GL decodes before filtering), linear ones as GL_RGBA16 from the packed
// texels Raster itself samples; GL's filter and wrap modes of the same names.
GLuint GlRenderer::Impl::texture(const Texture& t) {
    GLuint& name = textures[&t];
    if (name != 0) return name;
    glGenTextures(1, &name);
    glActiveTexture(GLenum(GL_TEXTURE0 + map_unit));
    glBindTexture(GL_TEXTURE_2D, name);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const bool mipmapped = t.filter == TextureFilter::trilinear && t.levels.size() > 1;
    const std::size_t levels = mipmapped ? t.levels.size() : 1;
    for (std::size_t k = 0; k < levels; ++k) {
        const TextureLevel& level = t.levels[k];
        if (t.srgb) {
            glTexImage2D(GL_TEXTURE_2D, GLint(k), GL_SRGB8_ALPHA8, level.width, level.height, 0, GL_RGBA,
                         GL_UNSIGNED_BYTE, srgb8_texels(level).data());
        } else {
            glTexImage2D(GL_TEXTURE_2D, GLint(k), GL_RGBA16, level.width, level.height, 0, GL_RGBA, GL_UNSIGNED_SHORT,
                         level.packed.data());
        }
    }
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, GLint(levels - 1));
    const bool nearest = t.filter == TextureFilter::nearest;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                    nearest     ? GL_NEAREST
                    : mipmapped ? GL_LINEAR_MIPMAP_LINEAR
                                : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, nearest ? GL_NEAREST : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap_mode(t.wrap_s));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap_mode(t.wrap_t));
    return name;
}

void GlRenderer::Impl::create_shadows(const Scene& scene) {
    // Scene bounds: the box of every caster's world-space vertices (blended
    // parts cast no shadow).
    glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (const SceneObject& object : scene.objects)
        for (const ModelPart& part : object.parts) {
            if (part.material.alpha_mode == AlphaMode::blend) continue;
            for (const glm::vec3& p : part.mesh->positions) {
                const glm::vec3 w = glm::vec3(object.model * part.transform * glm::vec4(p, 1.0f));
                lo = glm::min(lo, w);
                hi = glm::max(hi, w);
            }
        }
    const float r = 0.5f * glm::length(hi - lo);
    const glm::vec3 c = (lo + hi) * 0.5f;
    const GLuint vs = compile(GL_VERTEX_SHADER, depth_vertex_shader_source());
    const GLuint fs = compile(GL_FRAGMENT_SHADER, depth_fragment_shader_source());
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const Light& light = scene.lights[i];
        if (!light.shadow.enabled || !(r > 0.0f)) continue;
        ShadowTarget t;
        t.size = light.shadow.resolution;
        // The light frame: z = -d, x = normalize(cross(a, z)), y = cross(z, x),
        // which is gluLookAt's toward d with up a.
        const glm::vec3 d = glm::normalize(light.direction);
        const glm::vec3 a = std::fabs(d.y) > 0.99f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
        glm::mat4 projection;
        glm::vec3 o;
        if (light.type == LightType::spot) {
            o = light.position;
            t.near = 0.01f * r;
            t.far = glm::length(o - c) + r;
            projection = glm::perspective(2.0f * glm::radians(std::min(light.cutoff_deg, 85.0f)), 1.0f, t.near, t.far);
        } else {
            o = c - 2.0f * r * d;
            t.near = r;
            t.far = 3.0f * r;
            projection = glm::ortho(-r, r, -r, r, t.near, t.far);
        }
        t.view = glm::lookAt(o, o + d, a);
        t.clip = glm::scale(glm::mat4(1.0f), {1.0f, -1.0f, 1.0f}) * projection * t.view;
        glGenTextures(1, &t.texture);
        glActiveTexture(GLenum(GL_TEXTURE0 + shadows.size()));
        glBindTexture(GL_TEXTURE_2D, t.texture);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, t.size, t.size, 0, GL_RED, GL_FLOAT, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glGenRenderbuffers(1, &t.depth);
        glBindRenderbuffer(GL_RENDERBUFFER, t.depth);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, t.size, t.size);
        glGenFramebuffers(1, &t.fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.texture, 0);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            fail("the " + std::to_string(t.size) + "^2 R32F + DEPTH32F shadow map framebuffer is incomplete");
        // The lookup's uniforms in every program (a blended draw's has none:
        // their locations are -1, which GL ignores).
        const std::string n = std::to_string(i), prefix = "u_shadow" + n + ".";
        const glm::vec3 z = -d, x = glm::normalize(glm::cross(a, z)), y = glm::cross(z, x);
        for (const auto& [features, p] : programs) {
            const GLuint program = p.id;
            auto at = [program](const std::string& name) { return glGetUniformLocation(program, name.c_str()); };
            glUseProgram(program);
            glUniform1i(at("u_shadow_map" + n), GLint(shadows.size()));
            glUniform3fv(at(prefix + "origin"), 1, glm::value_ptr(o));
            glUniform3fv(at(prefix + "x"), 1, glm::value_ptr(x));
            glUniform3fv(at(prefix + "y"), 1, glm::value_ptr(y));
            glUniform3fv(at(prefix + "z"), 1, glm::value_ptr(z));
            glUniform1f(at(prefix + "scale"), light.type == LightType::spot
                                                  ? 1.0f / std::tan(glm::radians(std::min(light.cutoff_deg, 85.0f)))
                                                  : 1.0f / r);
            glUniform1f(at(prefix + "near"), t.near);
            glUniform1f(at(prefix + "far"), t.far);
            glUniform1f(at(prefix + "bias"), light.shadow.bias);
            glUniform1i(at(prefix + "size"), t.size);
            glUniform1i(at(prefix + "pcf"), light.shadow.pcf);
            glUniform1i(at(prefix + "perspective"), light.type == LightType::spot ? 1 : 0);
        }
        shadows.push_back(t);
    }
    if (shadows.empty()) {
        glDeleteShader(vs);
        glDeleteShader(fs);
        return;
    }
    depth_program = glCreateProgram();
    glAttachShader(depth_program, vs);
    glAttachShader(depth_program, fs);
    glLinkProgram(depth_program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    check_status(depth_program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, "depth program link");
    depth_mvp = glGetUniformLocation(depth_program, "u_light_mvp");
    depth_model_view = glGetUniformLocation(depth_program, "u_light_model_view");
    depth_near = glGetUniformLocation(depth_program, "u_near");
    depth_far = glGetUniformLocation(depth_program, "u_far");
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
}

void GlRenderer::Impl::set_cull() const {
    if (cull == Cull::none) {
        glDisable(GL_CULL_FACE);
    } else {
        glEnable(GL_CULL_FACE);
        glCullFace(cull == Cull::back ? GL_BACK : GL_FRONT);
    }
}

// Every object into every map, culling off; then the scene's state back.
void GlRenderer::Impl::draw_shadow_maps() {
    if (shadows.empty()) return;
    glUseProgram(depth_program);
    glDisable(GL_CULL_FACE);
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    for (const ShadowTarget& t : shadows) {
        glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
        glViewport(0, 0, t.size, t.size);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glUniform1f(depth_near, t.near);
        glUniform1f(depth_far, t.far);
        for (const DrawItem& item : items) {
            if (item.mesh->count == 0 || item.blend) continue;
            const glm::mat4 mvp = t.clip * item.model, mv = t.view * item.model;
            glUniformMatrix4fv(depth_mvp, 1, GL_FALSE, glm::value_ptr(mvp));
            glUniformMatrix4fv(depth_model_view, 1, GL_FALSE, glm::value_ptr(mv));
            glBindVertexArray(item.mesh->vao);
            if (item.mesh->indexed) glDrawElements(GL_TRIANGLES, item.mesh->count, GL_UNSIGNED_INT, nullptr);
            else glDrawArrays(GL_TRIANGLES, 0, item.mesh->count);
        }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, width, height);
    glClearColor(clear_color.x, clear_color.y, clear_color.z, 1.0f);
    set_cull();
}

const GpuMesh* GlRenderer::Impl::indexed_mesh(const MeshView& mesh) {
    auto m = std::make_unique<GpuMesh>();
    glGenVertexArrays(1, &m->vao);
    glBindVertexArray(m->vao);
    m->buffers[0] = upload(GL_ARRAY_BUFFER, mesh.positions);
    attribute(0, m->buffers[0]);
    m->buffers[1] = upload(GL_ARRAY_BUFFER, mesh.normals);
    attribute(1, m->buffers[1]);
    m->buffers[3] = upload(GL_ELEMENT_ARRAY_BUFFER, mesh.indices);
    surface_attributes(*m, mesh.uvs, mesh.colors);
    m->count = GLsizei(mesh.indices.size());
    m->indexed = true;
    glBindVertexArray(0);
    meshes.push_back(std::move(m));
    return meshes.back().get();
}

// Flat shading (docs/scene-format.md): the geometric face normal from the
// world positions, lit at the centroid. A mesh without normals is lit with
// its face normals in every mode. Both are per triangle, hence per corner.
const GpuMesh* GlRenderer::Impl::deindexed_mesh(const MeshView& mesh, const glm::mat4& model, bool flat) {
    std::vector<glm::vec3> positions, normals, centroids;
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec4> colors;
    positions.reserve(mesh.indices.size());
    normals.reserve(mesh.indices.size());
    if (flat) centroids.reserve(mesh.indices.size());
    if (!mesh.uvs.empty()) uvs.reserve(mesh.indices.size());
    if (!mesh.colors.empty()) colors.reserve(mesh.indices.size());
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        glm::vec3 corner[3], world[3];
        for (int k = 0; k < 3; ++k) {
            corner[k] = mesh.positions[mesh.indices[i + k]];
            world[k] = glm::vec3(model * glm::vec4(corner[k], 1.0f));
        }
        const glm::vec3 normal = glm::normalize(glm::cross(world[1] - world[0], world[2] - world[0]));
        const glm::vec3 centroid = (world[0] + world[1] + world[2]) / 3.0f;
        for (int k = 0; k < 3; ++k) {
            positions.push_back(corner[k]);
            normals.push_back(normal);
            if (flat) centroids.push_back(centroid);
            if (!mesh.uvs.empty()) uvs.push_back(mesh.uvs[mesh.indices[i + k]]);
            if (!mesh.colors.empty()) colors.push_back(mesh.colors[mesh.indices[i + k]]);
        }
    }
    auto m = std::make_unique<GpuMesh>();
    glGenVertexArrays(1, &m->vao);
    glBindVertexArray(m->vao);
    m->buffers[0] = upload(GL_ARRAY_BUFFER, positions);
    attribute(0, m->buffers[0]);
    m->buffers[1] = upload(GL_ARRAY_BUFFER, normals);
    attribute(1, m->buffers[1]);
    if (flat) {
        m->buffers[2] = upload(GL_ARRAY_BUFFER, centroids);
        attribute(2, m->buffers[2]);
    }
    surface_attributes(*m, uvs, colors);
    m->count = GLsizei(positions.size());
    m->world_normals = true;
    glBindVertexArray(0);
    meshes.push_back(std::move(m));
    return meshes.back().get();
}

GlRenderer::GlRenderer(const Scene& scene, WindowOrigin origin) : impl_(std::make_unique<Impl>()) {
    Impl& r = *impl_;
    r.origin = origin;
    r.width = scene.image.width;
    r.height = scene.image.height;
    r.samples = scene.samples;
    r.view_projection = scene.camera.projection(r.width, r.height) * scene.camera.view();
    // Negating y is exact in float, so clip x, z and w are Raster's own and
    // window y is Raster's y_w = (1 - y_ndc) / 2 * height.
    if (origin == WindowOrigin::top)
        r.view_projection = glm::scale(glm::mat4(1.0f), {1.0f, -1.0f, 1.0f}) * r.view_projection;
    r.create_context();
    GLint max_samples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (r.samples > max_samples)
        fail(std::to_string(r.samples) + " samples per pixel, more than GL_MAX_SAMPLES (" +
             std::to_string(max_samples) + ")");
    const auto blended = [](const ModelPart& part) { return part.material.alpha_mode == AlphaMode::blend; };
    // A surface draw as Raster's pipeline tells one (docs/textures.md, "Surface draws").
    const auto features_of = [&](const ModelPart& part) {
        const SurfaceMaterial& m = part.material;
        SurfaceFeatures f{.diffuse_map = bool(m.diffuse_map),
                          .specular_map = bool(m.specular_map),
                          .emission_map = bool(m.emission_map),
                          .alpha_map = bool(m.alpha_map),
                          .mask = m.alpha_mode == AlphaMode::mask,
                          .blend = blended(part)};
        f.surface = f != SurfaceFeatures{} || !part.mesh->colors.empty();
        return f;
    };
    for (const SceneObject& object : scene.objects)
        for (const ModelPart& part : object.parts) {
            const SurfaceFeatures f = features_of(part);
            r.srgb_target |= scene.render.srgb && (f.blend || (f.surface && r.samples > 1));
        }
    r.create_framebuffer();
    if (r.srgb_target) glEnable(GL_FRAMEBUFFER_SRGB);
    // The shadow maps take the units from 0, one per shadowed light at most.
    r.map_unit = int(std::count_if(scene.lights.begin(), scene.lights.end(),
                                   [](const Light& light) { return light.shadow.enabled; }));
    r.program(scene, {});
    // Attributes 3 and 4 of a mesh without them.
    glVertexAttrib2f(3, 0.0f, 0.0f);
    glVertexAttrib4f(4, 1.0f, 1.0f, 1.0f, 1.0f);

    // Draw items in draw_scene's order (docs/textures.md, "Transparency"):
    // every part that does not blend in scene order; then the objects with
    // blended parts, farthest first by the view-space depth of their whole
    // world-space box's center, ties in scene order, each object's blended
    // parts in their order.
    const bool flat = scene.render.shading == Shading::flat;
    const glm::mat4 view = scene.camera.view();
    std::map<const MeshView*, const GpuMesh*> shared;  // indexed uploads, one per distinct mesh
    std::vector<std::pair<float, std::vector<DrawItem>>> later;
    for (const SceneObject& object : scene.objects) {
        std::optional<Box> box;
        std::vector<DrawItem> blended_parts;
        for (const ModelPart& part : object.parts) {
            const MeshView& mesh = *part.mesh;
            const glm::mat4 model = object.model * part.transform;
            const GpuMesh* gpu = nullptr;
            if (flat || mesh.normals.empty()) {
                gpu = r.deindexed_mesh(mesh, model, flat);
            } else {
                const GpuMesh*& slot = shared[&mesh];
                if (!slot) slot = r.indexed_mesh(mesh);
                gpu = slot;
            }
            const glm::mat3 normal_matrix =
                gpu->world_normals ? glm::mat3(1.0f) : glm::transpose(glm::inverse(glm::mat3(model)));
            const SurfaceMaterial& m = part.material;
            const SurfaceFeatures features = features_of(part);
            DrawItem item{gpu, &r.program(scene, features), model, normal_matrix, m.shading};
            item.alpha = m.alpha;
            item.alpha_cutoff = m.alpha_cutoff;
            item.double_sided = m.double_sided;
            item.blend = features.blend;
            const std::shared_ptr<const Texture>* maps[map_count] = {&m.diffuse_map, &m.specular_map, &m.emission_map,
                                                                     &m.alpha_map};
            for (int k = 0; k < map_count; ++k)
                if (*maps[k]) item.maps[k] = r.texture(**maps[k]);
            if (item.blend) blended_parts.push_back(item);
            else r.items.push_back(item);
            if (mesh.positions.empty()) continue;
            const Box b = bounding_box(mesh, model);
            box = box ? Box{glm::min(box->min, b.min), glm::max(box->max, b.max)} : b;
        }
        if (box && !blended_parts.empty())
            later.emplace_back(-(view * glm::vec4(box->center(), 1.0f)).z, std::move(blended_parts));
    }
    std::stable_sort(later.begin(), later.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& [distance, parts] : later) r.items.insert(r.items.end(), parts.begin(), parts.end());

    glViewport(0, 0, r.width, r.height);
    glm::vec3 background = glm::clamp(scene.image.background, 0.0f, 1.0f);
    // An sRGB target encodes the clear color itself.
    if (scene.render.srgb && !r.srgb_target)
        background = {srgb_encode(background.x), srgb_encode(background.y), srgb_encode(background.z)};
    r.clear_color = background;
    glClearColor(background.x, background.y, background.z, 1.0f);
    glClearDepth(1.0);
    // Asked for explicitly: without it this context's llvmpipe rasterized
    // once per pixel and copied the result to every sample.
    if (r.samples > 1) glEnable(GL_MULTISAMPLE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    // Counter-clockwise in Raster's NDC; the y flip turns it clockwise in GL's.
    glFrontFace(origin == WindowOrigin::top ? GL_CW : GL_CCW);
    r.cull = scene.render.cull;
    r.set_cull();
    r.create_shadows(scene);
    if (const GLenum error = glGetError(); error != GL_NO_ERROR)
        fail("OpenGL error " + std::to_string(error) + " during setup");
}

GlRenderer::~GlRenderer() = default;

std::string GlRenderer::renderer_name() const {
    const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return name ? name : "(unknown)";
}

void GlRenderer::draw_frame() {
    Impl& r = *impl_;
    r.draw_shadow_maps();
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const Program* program = nullptr;
    bool blending = false, double_sided = false;
    for (const DrawItem& item : r.items) {
        if (item.mesh->count == 0) continue;
        if (item.program != program) {
            program = item.program;
            glUseProgram(program->id);
        }
        // The blended items come last: depth-tested, no depth written,
        // premultiplied over (the contract's "Transparency").
        if (item.blend && !blending) {
            blending = true;
            glEnable(GL_BLEND);
            glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
            glDepthMask(GL_FALSE);
        }
        if (item.double_sided != double_sided) {
            double_sided = item.double_sided;
            if (double_sided) glDisable(GL_CULL_FACE);
            else r.set_cull();
        }
        for (int k = 0; k < map_count; ++k) {
            if (item.maps[k] == 0) continue;
            glActiveTexture(GLenum(GL_TEXTURE0 + r.map_unit + k));
            glBindTexture(GL_TEXTURE_2D, item.maps[k]);
        }
        const ObjectUniforms& u = program->uniforms;
        const glm::mat4 mvp = r.view_projection * item.model;
        glUniformMatrix4fv(u.mvp, 1, GL_FALSE, glm::value_ptr(mvp));
        glUniformMatrix4fv(u.model, 1, GL_FALSE, glm::value_ptr(item.model));
        glUniformMatrix3fv(u.normal_matrix, 1, GL_FALSE, glm::value_ptr(item.normal_matrix));
        const Material& m = item.material;
        glUniform3fv(u.ka, 1, glm::value_ptr(m.ambient));
        glUniform3fv(u.kd, 1, glm::value_ptr(m.diffuse));
        glUniform3fv(u.ks, 1, glm::value_ptr(m.specular));
        glUniform3fv(u.ke, 1, glm::value_ptr(m.emission));
        glUniform1f(u.shininess, m.shininess);
        glUniform1f(u.alpha, item.alpha);
        glUniform1f(u.alpha_cutoff, item.alpha_cutoff);
        glBindVertexArray(item.mesh->vao);
        if (item.mesh->indexed) glDrawElements(GL_TRIANGLES, item.mesh->count, GL_UNSIGNED_INT, nullptr);
        else glDrawArrays(GL_TRIANGLES, 0, item.mesh->count);
    }
    if (blending) {
        glDisable(GL_BLEND);
        glDepthMask(GL_TRUE);  // the next frame's clear writes depth only with it
    }
    if (double_sided) r.set_cull();
    if (r.samples > 1) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, r.fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, r.resolve_fbo);
        glBlitFramebuffer(0, 0, r.width, r.height, 0, 0, r.width, r.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, r.fbo);
    }
    glFinish();
}

Framebuffer GlRenderer::read_color() const {
    const Impl& r = *impl_;
    std::vector<std::uint32_t> pixels(std::size_t(r.width) * r.height);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r.samples > 1 ? r.resolve_fbo : r.fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, r.width, r.height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    // glReadPixels returns window row 0 first: the image's top with
    // WindowOrigin::top, its bottom with GL's default. Bytes R, G, B, A in memory are the same
    // packing on both sides.
    Framebuffer out(r.width, r.height);
    for (int y = 0; y < r.height; ++y) {
        const int row = r.origin == WindowOrigin::top ? y : r.height - 1 - y;
        std::memcpy(out.color() + std::size_t(y) * r.width, pixels.data() + std::size_t(row) * r.width,
                    std::size_t(r.width) * sizeof(std::uint32_t));
    }
    return out;
}

}  // namespace raster::llvmpipe
