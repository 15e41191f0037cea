// Value types the renderer consumes: meshes, materials, lights, camera and
// render options (and FrameStats, the counts a frame reports). They mirror
// the scene format (docs/scene-format.md) one to one, so a scene file maps
// onto them without interpretation. All are plain values (copyable, no
// hidden sharing) but MeshView, a view of arrays kept elsewhere; angles are
// in degrees, positions and distances in world units, colors linear RGB
// with components usually in [0, 1] (larger values are allowed; the shaded
// result is clamped).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/export.hpp"

// glm's layout is part of Raster's ABI: the API passes glm vectors and
// matrices by value and in structs and vectors (Mesh::positions). A program
// that changes it (GLM_FORCE_DEFAULT_ALIGNED_GENTYPES with SIMD intrinsics
// makes a vec3 16 bytes) would link and then read the library's data wrong,
// so it fails to compile here instead. The library itself compiles these
// lines, so they state the layout it was built with (docs/api.md, "Versions
// and ABI").
static_assert(sizeof(glm::vec3) == 12 && alignof(glm::vec3) == 4 && sizeof(glm::vec4) == 16 &&
                  alignof(glm::vec4) == 4 && sizeof(glm::mat3) == 36 && sizeof(glm::mat4) == 64 &&
                  alignof(glm::mat4) == 4,
              "Raster: glm's layout differs from the one libraster was built with (packed floats: vec3 12 "
              "bytes, vec4 16, mat4 64, all aligned to 4); do not define GLM_FORCE_DEFAULT_ALIGNED_GENTYPES "
              "or other GLM_FORCE_* macros that change it");

namespace raster {

struct MeshView;

// An indexed triangle list in object space. `normals` is either empty (the
// renderer then uses face normals for every shading mode) or has one unit
// normal per position. Triangles wind counter-clockwise seen from their front.
// Every index must be < positions.size() and indices.size() a multiple of 3;
// Renderer::draw checks both. The renderer reads a mesh through its view
// (MeshView): a Mesh converts to one wherever a MeshView is taken.
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<std::uint32_t> indices;  // three per triangle
    // Optional, one per position or none: texture coordinates (OpenGL's, (0, 0)
    // at the image's bottom left) and linear RGBA vertex colors, as the mesh
    // files bring them. Renderer::draw_surface draws them (the texture
    // coordinates where the material has maps); Renderer::draw ignores them.
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec4> colors;

    std::size_t triangle_count() const { return indices.size() / 3; }
    // A view of the vectors, valid until one of them is resized or the mesh destroyed.
    operator MeshView() const;
};

// A mesh that is not owned: the same arrays as Mesh, as spans of memory
// someone else keeps (a Mesh, numpy arrays, a mapped file), read in place
// with no copy. The rules are Mesh's (empty normals, uvs or colors: none).
// What it views must stay alive and unchanged while the renderer reads it:
// for Renderer::draw until draw() returns, for a shadow caster until
// begin_frame() returns, for a ModelPart as long as the part (whose shared
// pointer owns it, share_mesh in mesh_io.hpp).
struct MeshView {
    std::span<const glm::vec3> positions;
    std::span<const glm::vec3> normals;
    std::span<const std::uint32_t> indices;  // three per triangle
    std::span<const glm::vec2> uvs;
    std::span<const glm::vec4> colors;

    std::size_t triangle_count() const { return indices.size() / 3; }
};

inline Mesh::operator MeshView() const { return {positions, normals, indices, uvs, colors}; }

// Phong material, linear RGB reflectances. Defaults are the scene format's.
struct Material {
    glm::vec3 ambient{0.2f};   // R_a
    glm::vec3 diffuse{0.8f};   // R_d
    glm::vec3 specular{0.0f};  // R_s
    glm::vec3 emission{0.0f};  // added unlit
    float shininess = 32.0f;   // the specular exponent, >= 0
};

// ambient: everywhere alike; directional: parallel rays, no position, no
// attenuation; point: from a position in all directions; spot: a point light
// limited to a cone around its direction.
enum class LightType : std::uint8_t { ambient, directional, point, spot };

// A light's shadow map (docs/scene-format.md, version 2, "Shadows"): an
// N x N map of linear depth in the contract's light frame, looked up with
// pcf x pcf percentage-closer filtering. Directional and spot lights only.
struct ShadowMapping {
    bool enabled = false;
    int resolution = 2048;  // N, 1 to 16384 (max_shadow_resolution)
    float bias = 0.001f;    // in linear depth units, >= 0
    int pcf = 3;            // 1, 3 or 5
};

struct SurfaceMaterial;

// An object that casts shadows (FrameSetup::shadow_casters, renderer.hpp): a
// mesh (a Mesh converts: {mesh, model}), its model matrix, and optionally its
// material: with alpha_mode mask, its alpha test shapes its shadow (the
// fragments the color pass discards cast none); any other material, or none,
// casts the whole mesh. What the view shows and the material must stay alive
// until begin_frame() returns; an empty view casts nothing.
struct ShadowCaster {
    MeshView mesh{};
    glm::mat4 model{1.0f};
    const SurfaceMaterial* material = nullptr;
};

// One light of the lighting equation (docs/scene-format.md, "The lighting
// equation"). An ambient light uses only `ambient` (its color); the others use
// all three color terms, scaled by attenuation and spot factor. `direction`
// need not be unit length but must not be zero (directional, spot).
struct Light {
    LightType type = LightType::ambient;
    glm::vec3 position{0.0f};                // point, spot: world space
    glm::vec3 direction{0.0f, -1.0f, 0.0f};  // directional, spot: the way light travels
    glm::vec3 ambient{0.0f};
    glm::vec3 diffuse{0.0f};
    glm::vec3 specular{0.0f};
    glm::vec3 attenuation{1.0f, 0.0f, 0.0f};  // point, spot: 1 / (a + b d + c d^2), d in world units
    float cutoff_deg = 180.0f;                // spot: half-angle of the cone, degrees
    float exponent = 0.0f;                    // spot: falloff exponent, >= 0
    ShadowMapping shadow{};                   // directional, spot: off unless enabled
};

// The scene format's `color` shortcut: `light` with diffuse and specular
// both `color`, as a light of one color usually has, e.g.
//   raster::with_color({.type = raster::LightType::point, .position = {2, 3, 2}}, glm::vec3(1.0f))
inline Light with_color(Light light, const glm::vec3& color) {
    light.diffuse = color;
    light.specular = color;
    return light;
}

// Throws raster::Error naming the light (`lights[i]`) for what would
// otherwise draw a meaningless or silently black picture: a directional,
// point or spot light with diffuse, specular and ambient all zero (it adds
// nothing: the light's color was forgotten; set it with with_color), a zero
// or non-finite direction (directional, spot), a non-finite color, or a
// shadow on a point or ambient light or with a resolution, bias or pcf
// outside ShadowMapping's ranges.
// Renderer::begin_frame takes the lights as they are; load_scene has
// checked a scene file's already.
RASTER_API void check_lights(std::span<const Light> lights);

// A pinhole camera's intrinsic parameters as computer vision gives them
// (OpenCV's camera matrix K), in OpenCV's pixel coordinates, where the center
// of the image's top-left pixel is (0, 0) (in window coordinates, renderer.hpp,
// it is (0.5, 0.5)). A point (X, Y, Z) of camera space (OpenCV's: x right,
// y down, z forward), Z > 0, is seen at u = (fx X + skew Y) / Z + cx,
// v = fy Y / Z + cy, which is window position (u + 0.5, v + 0.5).
struct RASTER_API Intrinsics {
    float fx = 1.0f;  // focal lengths in pixels: > 0 and finite
    float fy = 1.0f;
    float cx = 0.0f;  // principal point, OpenCV pixels
    float cy = 0.0f;
    float skew = 0.0f;

    // K = [fx skew cx; 0 fy cy; 0 0 1]. glm is column-major: K[2][0] is cx.
    glm::mat3 matrix() const;
};

// The camera of a frame, in one of two forms (the scene format's `camera`):
// - a look-at camera (`intrinsics` empty): `eye` looks at `target` with `up`
//   roughly up, through a symmetric perspective of vertical field of view
//   `fov_y_deg`, square pixels;
// - an intrinsics camera (`intrinsics` set): K as Intrinsics says, posed by
//   `extrinsics`, world to OpenCV camera space, a rigid transform (rotation
//   and translation; a scene file's 3x3 part is a rotation within 1e-4).
//   `eye`, `target`, `up` and `fov_y_deg` are then not used. A pose in
//   OpenGL's convention (y up, z backward) goes through opengl_to_opencv()
//   first; a camera-to-world pose is inverted.
// Off-center principal points and skew are exact: the projection is built
// from K, not approximated by a symmetric frustum. Both forms clip at
// `near_plane` and `far_plane`, distances along the view axis (camera Z),
// which map to depth 0 and 1 (renderer.hpp) as gluPerspective maps them.
// Expected: eye != target, `up` not parallel to target - eye,
// 0 < fov_y_deg < 180, fx and fy > 0, 0 < near_plane < far_plane
// (load_scene enforces these; the renderer does not check them).
//
// A look-at camera is the intrinsics camera of intrinsics_for() and
// world_to_camera(), and the renderer draws both alike: a look-at camera and
// the intrinsics camera built from those two give the same coverage and
// depth bit for bit.
struct RASTER_API Camera {
    glm::vec3 eye{0.0f, 0.0f, 3.0f};  // world space
    glm::vec3 target{0.0f};           // world space, the point looked at
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fov_y_deg = 45.0f;  // vertical field of view, degrees
    float near_plane = 0.1f;  // along the view axis, world units
    float far_plane = 100.0f;
    std::optional<Intrinsics> intrinsics{};  // set: an intrinsics camera
    glm::mat4 extrinsics{1.0f};              // with intrinsics: world to camera space (OpenCV)

    // K for a width x height image: *intrinsics, or a look-at camera's:
    // fy = (height / 2) / tan(fov_y / 2), fx = fy, cx = width / 2 - 0.5,
    // cy = height / 2 - 0.5, skew 0 (OpenCV pixels).
    Intrinsics intrinsics_for(int width, int height) const;
    // World to camera space in OpenCV's convention (x right, y down,
    // z forward): extrinsics, or a look-at camera's view() with y and z negated.
    glm::mat4 world_to_camera() const;
    // Its inverse, camera to world space (OpenCV's convention), formed in double.
    glm::mat4 camera_to_world() const;
    // The camera's center in world space: eye, or camera_to_world()'s translation.
    glm::vec3 position() const;
    // World to OpenGL eye space (x right, y up, looking down -z): gluLookAt,
    // or world_to_camera() with y and z negated.
    glm::mat4 view() const;
    // Eye to clip space (OpenGL's, z in [-w, w]) for a width x height image,
    // both > 0, from intrinsics_for(width, height) (docs/scene-format.md,
    // "Camera intrinsics"); for a look-at camera, gluPerspective's frustum.
    glm::mat4 projection(int width, int height) const;
};

// A world-to-camera pose in OpenGL's camera convention (x right, y up,
// z backward) as one in OpenCV's (x right, y down, z forward), for
// Camera::extrinsics: rows 1 and 2 (y and z) negated, which is exact and its
// own inverse.
RASTER_API glm::mat4 opengl_to_opencv(const glm::mat4& world_to_camera);

// Where the lighting equation is evaluated: per triangle, per vertex, per pixel.
enum class Shading : std::uint8_t { flat, gouraud, phong };
// The specular term: Phong (r.v), Blinn-Phong (n.h) or none.
enum class Reflection : std::uint8_t { phong, blinn_phong, lambert };
// Which triangles are dropped by facing (front = counter-clockwise on screen).
enum class Cull : std::uint8_t { back, front, none };

// The scene format's `render` block; see docs/scene-format.md for each field.
struct RenderOptions {
    Shading shading = Shading::phong;
    Reflection reflection = Reflection::phong;
    bool two_sided = false;  // light back faces with the flipped normal
    Cull cull = Cull::back;
    bool srgb = false;  // sRGB-encode colors (and the background) before rounding to 8 bits
};

// An object's placement: scale, then rotate `rotate_deg` degrees about
// `rotate_axis` (any non-zero length), then translate.
struct RASTER_API Transform {
    glm::vec3 scale{1.0f};
    glm::vec3 rotate_axis{0.0f, 1.0f, 0.0f};
    float rotate_deg = 0.0f;
    glm::vec3 translate{0.0f};

    // The model matrix T * R * S (object to world space).
    glm::mat4 matrix() const;
};

// Textures (docs/scene-format.md, "Textures and vertex colors"): OpenGL's
// GL_NEAREST, GL_LINEAR and GL_LINEAR_MIPMAP_LINEAR; GL_REPEAT,
// GL_CLAMP_TO_EDGE and GL_MIRRORED_REPEAT.
enum class TextureFilter : std::uint8_t { nearest, bilinear, trilinear };
enum class TextureWrap : std::uint8_t { repeat, clamp, mirror };

// One level of a texture: width x height linear RGBA texels, straight alpha,
// rows from the bottom as OpenGL counts them: texel (i, j) is
// texels[j * width + i], j = 0 the image's bottom row.
// `packed` is what sampling reads: the texels as 16-bit unsigned normalized
// RGBA (clamped to [0, 1]), two words a texel, R | G << 16 and B | A << 16
// (half the bytes and half the gathers of floats; 2^-17 from them).
// make_texture fills it; pack_texture_levels does for a texture built by hand.
struct TextureLevel {
    int width = 0;
    int height = 0;
    std::vector<glm::vec4> texels;
    std::vector<std::uint32_t> packed;
};

// A decoded image with its sampling state. Texels are stored linear (an
// sRGB-encoded image is decoded at load), so filtering needs no decode.
struct Texture {
    std::string source;                // where it came from, for messages: a file, or "model.glb: images[0]"
    std::vector<TextureLevel> levels;  // levels[0] the image; trilinear: the whole chain down to 1 x 1
    TextureFilter filter = TextureFilter::trilinear;
    TextureWrap wrap_s = TextureWrap::repeat;  // along u (x)
    TextureWrap wrap_t = TextureWrap::repeat;  // along v (y)
    bool srgb = true;                          // the image was sRGB-encoded (and has been decoded)
};

// Limits of one image, so that a small hostile PNG or JPEG cannot ask for
// gigabytes: each side at most 8192 texels, at most 2^24 texels (a
// 4096 x 4096 image: 256 MiB of linear texels, 341 MiB with its mipmaps).
inline constexpr int max_texture_side = 8192;
inline constexpr std::size_t max_texture_texels = std::size_t(1) << 24;

// How a surface's alpha is used (docs/scene-format.md, "Transparency").
enum class AlphaMode : std::uint8_t { opaque, mask, blend };

// A mesh file's material as the scene format maps it (docs/mesh-files.md):
// the Phong terms, alpha, and maps, shared between the parts that use them.
// A map's RGB multiplies its term (the diffuse map R_d and R_a, and its alpha
// `alpha`); a missing map is white.
struct SurfaceMaterial {
    Material shading;
    float alpha = 1.0f;
    AlphaMode alpha_mode = AlphaMode::opaque;
    float alpha_cutoff = 0.5f;  // mask: fragments with alpha below it are discarded
    bool double_sided = false;  // true: drawn without culling (glTF doubleSided)
    std::shared_ptr<const Texture> diffuse_map{}, specular_map{}, emission_map{};
    std::shared_ptr<const Texture> alpha_map{};  // MTL map_d: its red channel multiplies alpha
    std::string name{};                          // as the file names it, or "" (for messages and tools)
};

// What one frame did; counts are summed over its draws.
struct FrameStats {
    std::uint64_t triangles_in = 0;       // submitted
    std::uint64_t triangles_clipped = 0;  // cut by the near/far/guard-band planes
    std::uint64_t triangles_culled = 0;   // facing, zero area, outside the frustum, non-finite
    std::uint64_t triangles_drawn = 0;    // reached the rasterizer (after clipping)
    std::uint64_t pixels_shaded = 0;      // passed the depth test
    // The frame's shadow maps (begin_frame draws them): triangles that
    // reached their rasterizer, texels whose depth a triangle wrote, and the
    // wall-clock milliseconds of the pass.
    std::uint64_t shadow_triangles = 0;
    std::uint64_t shadow_texels = 0;
    double shadow_ms = 0.0;
};
// The API structs' layout as the library was built (see the glm check above;
// a change here is an ABI change, docs/api.md "Versions and ABI").
static_assert(sizeof(Material) == 52 && offsetof(Material, shininess) == 48, "Raster: Material's layout changed");
static_assert(sizeof(Light) == 100 && offsetof(Light, position) == 4 && offsetof(Light, attenuation) == 64 &&
                  offsetof(Light, exponent) == 80 && offsetof(Light, shadow) == 84,
              "Raster: Light's layout changed");
static_assert(sizeof(Intrinsics) == 20, "Raster: Intrinsics' layout changed");
static_assert(sizeof(Camera) == 136 && offsetof(Camera, intrinsics) == 48 && offsetof(Camera, extrinsics) == 72,
              "Raster: Camera's layout changed");
static_assert(sizeof(RenderOptions) == 5, "Raster: RenderOptions' layout changed");
static_assert(sizeof(Transform) == 40 && offsetof(Transform, translate) == 28, "Raster: Transform's layout changed");

}  // namespace raster
