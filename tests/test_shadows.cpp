// Shadow maps (docs/scene-format.md, "Shadows"): an analytic oracle (a
// sphere above a plane, its shadow ray-cast exactly), the map against an
// independent depth rasterization in double, the map bit for bit across
// ISAs and thread counts, and the edge cases of the contract.
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "isa_under_test.hpp"
#include "pipeline/lighting.hpp"
#include "pipeline/vertex.hpp"
#include "pipeline/shadow_map.hpp"
#include "pipeline/thread_pool.hpp"
#include "raster/error.hpp"
#include "raster/mesh_io.hpp"
#include "raster/renderer.hpp"

using namespace raster;
using namespace raster::pipeline;

namespace {

constexpr float sphere_radius = 0.6f;
const glm::vec3 sphere_center{0.0f, 1.2f, 0.0f};
constexpr float plane_size = 8.0f;

struct ShadowScene {
    Mesh plane = make_plane(plane_size, 1);
    Mesh sphere = make_sphere(sphere_radius, 64, 128);
    glm::mat4 sphere_model = glm::translate(glm::mat4(1.0f), sphere_center);
    std::vector<ShadowCaster> casters() const { return {{plane, glm::mat4(1.0f)}, {sphere, sphere_model}}; }
};

Light directional_light(int resolution, int pcf = 1) {
    Light l = with_color({.type = LightType::directional, .direction = {-0.3f, -1.0f, -0.2f}}, glm::vec3(1.0f));
    l.shadow = {.enabled = true, .resolution = resolution, .pcf = pcf};
    return l;
}

Light spot_light(int resolution, float cutoff = 60.0f, int pcf = 1) {
    const glm::vec3 position{0.5f, 5.0f, 0.3f};
    Light l = with_color({.type = LightType::spot, .position = position, .direction = -position, .cutoff_deg = cutoff},
                         glm::vec3(1.0f));
    l.shadow = {.enabled = true, .resolution = resolution, .pcf = pcf};
    return l;
}

// A top-down camera over the plane.
Camera top_camera() { return {.eye = {0.0f, 10.0f, 0.0f}, .target = {0.0f, 0.0f, 0.0f}, .up = {0.0f, 0.0f, -1.0f}}; }

const Framebuffer& draw(Renderer& renderer, const ShadowScene& scene, std::span<const Light> lights,
                        std::span<const ShadowCaster> casters, Shading shading = Shading::phong) {
    const Material white{.ambient = glm::vec3(0.0f), .diffuse = glm::vec3(1.0f)};
    FrameSetup setup{.camera = top_camera(), .lights = lights, .options = {.shading = shading, .cull = Cull::none}};
    setup.shadow_casters = casters;
    renderer.begin_frame(setup);
    renderer.draw(scene.plane, white, glm::mat4(1.0f));
    renderer.draw(scene.sphere, white, scene.sphere_model);
    renderer.end_frame();
    return renderer.framebuffer();
}

struct OracleResult {
    int plane_pixels = 0, checked = 0, mismatches = 0, mismatches_in_band = 0;
    double widest_mismatch = 0.0;  // in texels from the boundary
};

// Ray-casts the camera's view of the plane, and from each plane point the
// exact sphere toward the light: shadowed iff that ray passes within the
// radius of the center. `texel` is a map texel's size at the sphere.
OracleResult oracle(const Framebuffer& fb, const Light& light, double texel) {
    const Camera camera = top_camera();
    const int w = fb.width(), h = fb.height();
    const glm::dmat4 to_world = glm::inverse(glm::dmat4(camera.view()));
    const double tan_half = std::tan(glm::radians(double(camera.fov_y_deg)) / 2.0);
    const glm::dvec3 eye(camera.eye), c(sphere_center);
    OracleResult r;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const double nx = 2.0 * (i + 0.5) / w - 1.0, ny = 1.0 - 2.0 * (j + 0.5) / h;
            const glm::dvec3 dir =
                glm::normalize(glm::dvec3(to_world * glm::dvec4(nx * tan_half * w / h, ny * tan_half, -1.0, 0.0)));
            // Pixels that see the sphere (with a margin for its silhouette) are not the plane's.
            const glm::dvec3 to_center = c - eye;
            const double along = glm::dot(to_center, dir);
            if (glm::length(to_center - along * dir) < sphere_radius + 0.02) continue;
            const glm::dvec3 p = eye + dir * (-eye.y / dir.y);
            if (std::fabs(p.x) > plane_size / 2 - 0.05 || std::fabs(p.z) > plane_size / 2 - 0.05) continue;
            ++r.plane_pixels;
            const glm::dvec3 l = light.type == LightType::directional ? -glm::normalize(glm::dvec3(light.direction))
                                                                      : glm::normalize(glm::dvec3(light.position) - p);
            const glm::dvec3 cp = c - p;
            const double distance = glm::dot(cp, l) > 0.0 ? glm::length(glm::cross(cp, l)) : 1e9;
            const bool shadowed = distance < sphere_radius;
            const bool rendered_dark = (fb.pixel(i, j) & 0xff) < 32;  // lit: n.l > 0.8 of 255
            const double from_boundary = std::fabs(distance - sphere_radius) / texel;
            if (shadowed != rendered_dark) {
                ++r.mismatches;
                r.widest_mismatch = std::max(r.widest_mismatch, from_boundary);
            }
            if (from_boundary <= 2.0) {
                r.mismatches_in_band += shadowed != rendered_dark;
                continue;
            }
            ++r.checked;
        }
    return r;
}

// Scene bounds of ShadowScene, as the contract defines them.
double scene_half_diagonal() {
    const double height = sphere_center.y + sphere_radius;
    return 0.5 * std::sqrt(2.0 * plane_size * plane_size + height * height);
}

// The map's texels as a row-major N x N array.
std::vector<float> map_texels(const ShadowLookup& m) {
    std::vector<float> out(std::size_t(m.resolution) * std::size_t(m.resolution));
    for (int j = 0; j < m.resolution; ++j)
        for (int i = 0; i < m.resolution; ++i)
            out[std::size_t(j) * std::size_t(m.resolution) + std::size_t(i)] = m.texels[shadow_texel(i, j, m.stride)];
    return out;
}

// Border texels (shadow_lookup.hpp) that differ from the map's texel
// nearest them, the one the contract's clamped indices read.
int border_mismatches(const ShadowLookup& m) {
    const int n = m.resolution;
    int wrong = 0;
    for (int j = -shadow_border; j < n + shadow_border; ++j)
        for (int i = -shadow_border; i < n + shadow_border; ++i) {
            if (i >= 0 && i < n && j >= 0 && j < n) continue;
            const float want = m.texels[shadow_texel(std::clamp(i, 0, n - 1), std::clamp(j, 0, n - 1), m.stride)];
            wrong += std::memcmp(&m.texels[shadow_texel(i, j, m.stride)], &want, sizeof want) != 0;
        }
    return wrong;
}

// The least and greatest texel of each summary square, from the map's
// texels (ShadowLookup::summary's layout).
std::vector<float> brute_summary(const ShadowLookup& m) {
    const int n = m.resolution, columns = shadow_summary_columns(n);
    std::vector<float> out(2 * std::size_t(columns) * std::size_t(columns));
    for (int b = 0; b < columns; ++b)
        for (int a = 0; a < columns; ++a) {
            float lo = std::numeric_limits<float>::infinity(), hi = -lo;
            for (int j = b * shadow_summary_tile; j < std::min(n, (b + 1) * shadow_summary_tile); ++j)
                for (int i = a * shadow_summary_tile; i < std::min(n, (a + 1) * shadow_summary_tile); ++i) {
                    lo = std::min(lo, m.texels[shadow_texel(i, j, m.stride)]);
                    hi = std::max(hi, m.texels[shadow_texel(i, j, m.stride)]);
                }
            out[2 * std::size_t(b * columns + a)] = lo;
            out[2 * std::size_t(b * columns + a) + 1] = hi;
        }
    return out;
}

// Summary squares that differ from the map's texels under them.
int summary_mismatches(const ShadowLookup& m) {
    const std::vector<float> want = brute_summary(m);
    int wrong = 0;
    for (std::size_t k = 0; k < want.size(); ++k) wrong += std::memcmp(&m.summary[k], &want[k], sizeof(float)) != 0;
    return wrong;
}

std::vector<float> render_map(const Light& light, std::span<const ShadowCaster> casters, Isa isa, int threads,
                              std::uint64_t* texels_written = nullptr) {
    ThreadPool pool(threads);
    ShadowMaps maps(pool, backend_for(isa));
    const Light lights[] = {light};
    maps.render(lights, casters, std::numeric_limits<std::uint64_t>::max());
    if (texels_written) *texels_written = maps.texels();
    REQUIRE(maps.lookups()[0] != nullptr);
    CHECK(border_mismatches(*maps.lookups()[0]) == 0);
    CHECK(summary_mismatches(*maps.lookups()[0]) == 0);
    return map_texels(*maps.lookups()[0]);
}

// An independent depth rasterization of the casters in the light frame, in
// double: light-space coordinates from the contract's formulas, a texel
// center covered when strictly inside (ties, which the fill rule settles,
// are counted apart), depth (Z - near) / (far - near) with Z interpolated
// as 1/Z is for a spot. Returns the depth map and marks texels within 1e-3
// texel of an edge in `edge`.
std::vector<double> reference_map(const ShadowLookup& m, std::span<const ShadowCaster> casters,
                                  std::vector<bool>& edge) {
    const int n = m.resolution;
    std::vector<double> depth(std::size_t(n) * std::size_t(n), 1.0);
    edge.assign(depth.size(), false);
    const glm::dvec3 o(m.origin), ax(m.x), ay(m.y), az(m.z);
    for (const ShadowCaster& caster : casters) {
        const MeshView& mesh = caster.mesh;
        for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
            double s[3], u[3], z[3];
            bool usable = true;
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3 p = glm::dvec3(glm::dmat4(caster.model) *
                                                glm::dvec4(glm::dvec3(mesh.positions[mesh.indices[3 * t + k]]), 1.0));
                const double x = glm::dot(p - o, ax), y = glm::dot(p - o, ay), zz = -glm::dot(p - o, az);
                const double q = m.perspective ? zz : 1.0;
                // Triangles reaching outside [near, far] are left out of the comparison.
                if (zz < m.near || zz > m.far) usable = false;
                s[k] = (1.0 + x * m.scale / q) * n / 2.0;
                u[k] = (1.0 - y * m.scale / q) * n / 2.0;
                z[k] = zz;
            }
            if (!usable) continue;
            const double area = (s[1] - s[0]) * (u[2] - u[0]) - (s[2] - s[0]) * (u[1] - u[0]);
            if (area == 0.0) continue;
            const int i0 = std::max(0, int(std::floor(std::min({s[0], s[1], s[2]}))));
            const int i1 = std::min(n - 1, int(std::ceil(std::max({s[0], s[1], s[2]}))));
            const int j0 = std::max(0, int(std::floor(std::min({u[0], u[1], u[2]}))));
            const int j1 = std::min(n - 1, int(std::ceil(std::max({u[0], u[1], u[2]}))));
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i) {
                    const double px = i + 0.5, py = j + 0.5;
                    double b[3];
                    for (int k = 0; k < 3; ++k) {
                        const int a = (k + 1) % 3, c = (k + 2) % 3;
                        b[k] = ((s[c] - s[a]) * (py - u[a]) - (u[c] - u[a]) * (px - s[a])) / area;
                    }
                    const double least = std::min({b[0], b[1], b[2]});
                    const std::size_t at = std::size_t(j) * std::size_t(n) + std::size_t(i);
                    if (std::fabs(least) < 1e-3) edge[at] = true;
                    if (least <= 0.0) continue;
                    double zz;
                    if (m.perspective) zz = 1.0 / (b[0] / z[0] + b[1] / z[1] + b[2] / z[2]);
                    else zz = b[0] * z[0] + b[1] * z[1] + b[2] * z[2];
                    depth[at] = std::min(depth[at], std::clamp((zz - m.near) / (m.far - m.near), 0.0, 1.0));
                }
        }
    }
    return depth;
}

}  // namespace

TEST_SUITE("shadows") {
    TEST_CASE("analytic oracle: a sphere's shadow on a plane, directional and spot, pcf 1") {
        const ShadowScene scene;
        const std::vector<ShadowCaster> casters = scene.casters();
        constexpr int resolution = 1024;
        const double r = scene_half_diagonal();
        SUBCASE("directional") {
            const Light lights[] = {directional_light(resolution)};
            Renderer renderer(512, 512);
            const OracleResult o = oracle(draw(renderer, scene, lights, casters), lights[0], 2.0 * r / resolution);
            MESSAGE("directional: " << o.plane_pixels << " plane pixels, " << o.checked << " checked, " << o.mismatches
                                    << " disagree, all within " << o.widest_mismatch << " texels of the boundary");
            CHECK(o.checked > 100000);
            CHECK(o.mismatches == o.mismatches_in_band);
        }
        SUBCASE("spot") {
            const Light lights[] = {spot_light(resolution)};
            Renderer renderer(512, 512);
            const double to_sphere = glm::length(lights[0].position - sphere_center);
            const double texel = 2.0 * to_sphere * std::tan(glm::radians(60.0)) / resolution;
            const OracleResult o = oracle(draw(renderer, scene, lights, casters), lights[0], texel);
            MESSAGE("spot: " << o.plane_pixels << " plane pixels, " << o.checked << " checked, " << o.mismatches
                             << " disagree, all within " << o.widest_mismatch << " texels of the boundary");
            CHECK(o.checked > 100000);
            CHECK(o.mismatches == o.mismatches_in_band);
        }
    }

    TEST_CASE("the map against an independent depth rasterization in double") {
        const ShadowScene scene;
        const std::vector<ShadowCaster> casters = scene.casters();
        for (const Light& light : {directional_light(256), spot_light(256)}) {
            CAPTURE(int(light.type));
            ThreadPool pool(2);
            ShadowMaps maps(pool, backend_for(test::isa_under_test()));
            const Light lights[] = {light};
            maps.render(lights, casters, std::numeric_limits<std::uint64_t>::max());
            const ShadowLookup& m = *maps.lookups()[0];
            const std::vector<float> got = map_texels(m);
            std::vector<bool> edge;
            const std::vector<double> want = reference_map(m, casters, edge);
            int coverage_differs = 0, covered = 0;
            double worst = 0.0;
            for (std::size_t k = 0; k < got.size(); ++k) {
                if (edge[k]) continue;
                const bool a = got[k] < 1.0f, b = want[k] < 1.0;
                covered += b;
                if (a != b) {
                    ++coverage_differs;
                    continue;
                }
                worst = std::max(worst, std::fabs(double(got[k]) - want[k]));
            }
            MESSAGE("map " << m.resolution << "^2: " << covered << " texels covered, " << coverage_differs
                           << " off-edge texels differ in coverage, depth within " << worst);
            CHECK(covered > 1000);
            // Vertices snap to 1/256 texel: a texel center farther than 1e-3 texel
            // from every edge is covered alike, and depth moves by at most the
            // steepest slope here (the plane seen edge-on by the spot, ~0.07 a
            // texel) times that half step: 1.4e-4, a seventh of the default bias.
            CHECK(coverage_differs == 0);
            CHECK(worst < 2e-4);
        }
    }

    TEST_CASE("several shadowed lights each keep their own map") {
        // The lookups were taken while the maps were still being added, and
        // pointed into storage that moved (a crash seen with two lights).
        const ShadowScene scene;
        const std::vector<ShadowCaster> casters = scene.casters();
        ThreadPool pool(1);
        ShadowMaps maps(pool, backend_for(test::isa_under_test()));
        const Light lights[] = {spot_light(64), Light{}, directional_light(96), spot_light(32)};
        maps.render(lights, casters, std::numeric_limits<std::uint64_t>::max());
        REQUIRE(maps.lookups().size() == 4);
        CHECK(maps.lookups()[0]->resolution == 64);
        CHECK(maps.lookups()[1] == nullptr);
        CHECK(maps.lookups()[2]->resolution == 96);
        CHECK_FALSE(maps.lookups()[2]->perspective);
        CHECK(maps.lookups()[3]->resolution == 32);
    }

    TEST_CASE("the map is bit-identical across ISAs and thread counts") {
        const ShadowScene scene;
        const std::vector<ShadowCaster> casters = scene.casters();
        for (const Light& light : {directional_light(700), spot_light(700)}) {
            std::uint64_t written_reference = 0, written = 0;
            const std::vector<float> reference = render_map(light, casters, Isa::scalar, 1, &written_reference);
            for (const int threads : {1, 3}) {
                const std::vector<float> got = render_map(light, casters, test::isa_under_test(), threads, &written);
                CHECK(std::memcmp(got.data(), reference.data(), got.size() * sizeof(float)) == 0);
            }
            CHECK(written_reference > 0);
        }
    }

    TEST_CASE("every shading mode within 1/255 of scalar, pcf 1, 3 and 5") {
        const ShadowScene scene;
        const std::vector<ShadowCaster> casters = scene.casters();
        for (const int pcf : {1, 3, 5})
            for (const Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
                CAPTURE(pcf);
                CAPTURE(int(shading));
                const Light lights[] = {spot_light(512, 60.0f, pcf), directional_light(512, pcf)};
                Renderer reference(256, 256, {.isa = Isa::scalar});
                Renderer candidate(256, 256, {.isa = test::isa_under_test()});
                const Framebuffer& want = draw(reference, scene, lights, casters, shading);
                const Framebuffer& got = draw(candidate, scene, lights, casters, shading);
                int worst = 0, shadowed = 0;
                for (int y = 0; y < 256; ++y)
                    for (int x = 0; x < 256; ++x) {
                        const std::uint32_t a = want.pixel(x, y), b = got.pixel(x, y);
                        for (int ch = 0; ch < 24; ch += 8)
                            worst = std::max(worst, std::abs(int(a >> ch & 0xff) - int(b >> ch & 0xff)));
                        shadowed += (a & 0xff) < 128;
                    }
                CHECK(shadowed > 100);
                CHECK(worst <= 1);
            }
    }

    TEST_CASE("edge cases: light inside the bounds, wide spots, the near plane, empty bounds, resolution 1") {
        const ShadowScene scene;
        const std::vector<ShadowCaster> casters = scene.casters();
        const auto finite_map = [](const std::vector<float>& map) {
            return std::all_of(map.begin(), map.end(), [](float d) { return d >= 0.0f && d <= 1.0f; });
        };
        // A spot inside the scene bounds, below the sphere, looking up: the
        // plane is behind it and the sphere in front.
        Light inside = spot_light(128);
        inside.position = {0.0f, 0.3f, 0.0f};
        inside.direction = {0.0f, 1.0f, 0.0f};
        const std::vector<float> up = render_map(inside, casters, test::isa_under_test(), 2);
        CHECK(finite_map(up));
        CHECK(std::count_if(up.begin(), up.end(), [](float d) { return d < 1.0f; }) > 100);
        // Cutoffs of 85 and more all take h = 85 degrees.
        const std::vector<float> at85 = render_map(spot_light(128, 85.0f), casters, test::isa_under_test(), 2);
        const std::vector<float> at120 = render_map(spot_light(128, 120.0f), casters, test::isa_under_test(), 2);
        CHECK(finite_map(at85));
        CHECK(at85 == at120);
        // A plane through the spot's position spans its near plane: clipped, not dropped.
        Light level = spot_light(128, 80.0f);
        level.position = {0.0f, 0.0f, 0.0f};
        level.direction = {1.0f, -0.2f, 0.0f};
        const std::vector<float> spanning = render_map(level, casters, test::isa_under_test(), 2);
        CHECK(finite_map(spanning));
        CHECK(std::count_if(spanning.begin(), spanning.end(), [](float d) { return d < 1.0f; }) > 500);
        // Resolution 1: one texel, the nearest depth at the map's center.
        const std::vector<float> one = render_map(directional_light(1), casters, test::isa_under_test(), 2);
        REQUIRE(one.size() == 1);
        CHECK(one[0] < 1.0f);
        // Empty bounds: no casters, so no map and every point lit; the
        // picture is the unshadowed one.
        const Light shadowed[] = {directional_light(64)};
        Light plain_light = shadowed[0];
        plain_light.shadow.enabled = false;
        const Light plain[] = {plain_light};
        Renderer a(64, 64), b(64, 64);
        const Framebuffer& with_empty = draw(a, scene, shadowed, {});
        const Framebuffer& without = draw(b, scene, plain, {});
        CHECK(std::memcmp(with_empty.color(), without.color(), 64 * 64 * 4) == 0);
        CHECK(a.stats().shadow_triangles == 0);
    }

    TEST_CASE("resolution 16384 draws, and is refused past the memory bound") {
        const ShadowScene scene;
        const std::vector<ShadowCaster> casters = scene.casters();
        const Light lights[] = {directional_light(16384)};
        Renderer renderer(32, 32, {.threads = 2});
        draw(renderer, scene, lights, casters);
        CHECK(renderer.stats().shadow_texels > 16384ull * 16384ull / 4);
        // An address-space limit below the 1.03 GiB map: refused with the light
        // named, before anything is drawn. Not under the sanitizers, whose
        // shadow memory an address-space limit would starve.
#ifdef RASTER_SANITIZER_ALLOCATOR
        return;
#endif
        rlimit saved{};
        REQUIRE(::getrlimit(RLIMIT_AS, &saved) == 0);
        Renderer small(32, 32, {.threads = 1});
        rlimit tight = saved;
        tight.rlim_cur = rlim_t(512) << 20;
        REQUIRE(::setrlimit(RLIMIT_AS, &tight) == 0);
        std::string message;
        try {
            draw(small, scene, lights, casters);
        } catch (const Error& e) {
            message = e.what();
        }
        ::setrlimit(RLIMIT_AS, &saved);
        CHECK(message.find("lights[0] 16384x16384") != std::string::npos);
        CHECK(message.find("1.03 GiB") != std::string::npos);  // the texels and their summary
    }

    TEST_CASE("a masked caster's shadow has the holes its alpha test cuts") {
        // A 2 x 2 quad at height 1 over the floor whose diffuse map is
        // transparent in its middle 2 x 2 of 4 x 4 texels (nearest), so
        // quad points within 0.5 of its center are discarded.
        const Mesh floor = make_plane(plane_size, 1), quad = make_plane(2.0f, 4);
        const glm::mat4 lifted = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 1.0f, 0.0f));
        std::vector<std::uint8_t> rgba(4 * 4 * 4, 255);
        for (const int j : {1, 2})
            for (const int i : {1, 2}) rgba[std::size_t(4 * (4 * j + i) + 3)] = 0;
        SurfaceMaterial masked, opaque;
        masked.alpha_mode = AlphaMode::mask;
        masked.diffuse_map = std::make_shared<const Texture>(make_texture(4, 4, rgba, false, TextureFilter::nearest));
        opaque.diffuse_map = masked.diffuse_map;
        for (const Light& light : {directional_light(256), spot_light(256)}) {
            CAPTURE(int(light.type));
            const ShadowCaster with_mask[] = {{floor, glm::mat4(1.0f)}, {quad, lifted, &masked}};
            const ShadowCaster without_mask[] = {{floor, glm::mat4(1.0f)}, {quad, lifted, &opaque}};
            const ShadowCaster floor_only[] = {{floor, glm::mat4(1.0f)},
                                               {quad, lifted * glm::scale(glm::mat4(1.0f), glm::vec3(1e-3f))}};
            ThreadPool pool(1);
            ShadowMaps maps(pool, backend_for(test::isa_under_test()));
            const Light lights[] = {light};
            const auto depth_at = [&](std::span<const ShadowCaster> casters, const glm::vec3& p) {
                maps.render(lights, casters, std::numeric_limits<std::uint64_t>::max());
                const ShadowLookup& m = *maps.lookups()[0];
                const glm::vec3 d = p - m.origin;
                const float z = -glm::dot(d, m.z), k = m.perspective ? m.scale / z : m.scale;
                const float half = 0.5f * float(m.resolution);
                const int i = int(std::floor((1.0f + glm::dot(d, m.x) * k) * half));
                const int j = int(std::floor((1.0f - glm::dot(d, m.y) * k) * half));
                return m.texels[shadow_texel(i, j, m.stride)];
            };
            const glm::vec3 hole(0.1f, 1.0f, -0.1f), solid(0.75f, 1.0f, 0.7f);
            // The floor alone over the hole (the scene bounds kept by a tiny quad).
            const float floor_depth = depth_at(floor_only, hole);
            CHECK(depth_at(with_mask, hole) == floor_depth);
            CHECK(depth_at(without_mask, hole) < floor_depth - 0.01f);
            CHECK(depth_at(with_mask, solid) == depth_at(without_mask, solid));
            CHECK(depth_at(with_mask, solid) < depth_at(floor_only, solid) - 0.01f);
            // Alpha is 0 or 1 here, far from the cutoff: the same map on every ISA.
            const std::vector<float> reference = render_map(light, with_mask, Isa::scalar, 1);
            const std::vector<float> got = render_map(light, with_mask, test::isa_under_test(), 3);
            CHECK(std::memcmp(got.data(), reference.data(), got.size() * sizeof(float)) == 0);
        }
    }

    TEST_CASE("the summary's shortcut gives the per-texel count: random maps and lookups, every ISA") {
        // A directional map in the identity frame (s = (1 + x) N / 2,
        // t = (1 - y) N / 2, depth -z), of random plateaus with scattered
        // outliers, looked up in clusters of 16 points (a lane group at every
        // width) near summary square edges, the map's border and beyond it,
        // at depths equal to, next to and away from the texels'; V must be
        // what counting the clamped window's texels gives, exactly.
        const Backend& backend = backend_for(test::isa_under_test());
        std::mt19937 rng(2026);
        const auto uniform = [&](float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); };
        const auto pick = [&](int count) { return int(rng() % unsigned(count)); };
        int groups = 0, decided = 0;
        for (const int n : {72, 100, 37})
            for (const int pcf : {1, 3, 5})
                for (const float bias : {0.0f, 1.0f / 256.0f}) {
                    ShadowLookup m;
                    m.resolution = n;
                    m.stride = shadow_stride(n);
                    m.bias = bias;
                    m.pcf = pcf;
                    m.near = 0.0f;
                    m.far = 1.0f;
                    m.scale = 1.0f;
                    std::vector<float> buffer(std::size_t(m.stride) * std::size_t(n + 2 * shadow_border + 1),
                                              std::numeric_limits<float>::quiet_NaN());
                    float* const origin = buffer.data() + shadow_texel(shadow_row_start, shadow_border, m.stride);
                    const int cell_w = 4 + pick(20), cell_h = 4 + pick(20);
                    std::vector<float> cells(64 * 64);
                    for (float& c : cells) c = float(pick(33)) / 32.0f;
                    std::vector<float> texels(std::size_t(n) * std::size_t(n));
                    for (int j = 0; j < n; ++j)
                        for (int i = 0; i < n; ++i)
                            texels[std::size_t(j * n + i)] = pick(20) == 0
                                                                 ? float(pick(33)) / 32.0f
                                                                 : cells[std::size_t(j / cell_h * 64 + i / cell_w)];
                    for (int j = -shadow_border; j < n + shadow_border; ++j)
                        for (int i = -shadow_border; i < n + shadow_border; ++i)
                            origin[shadow_texel(i, j, m.stride)] =
                                texels[std::size_t(std::clamp(j, 0, n - 1) * n + std::clamp(i, 0, n - 1))];
                    m.texels = origin;
                    const std::vector<float> summary = brute_summary(m);
                    m.summary = summary.data();

                    ShadeLight light;
                    light.to_light = {0.0f, 0.0f, 1.0f};
                    light.kd = glm::vec3(1.0f);
                    light.shadow = &m;
                    const ShadeLight lights[] = {light};
                    ShadeParams shade;
                    shade.eye = {0.0f, 0.0f, 10.0f};
                    shade.light_count = 1;

                    const float half = 0.5f * float(n);
                    const auto texel_at = [&](int i, int j) {
                        return texels[std::size_t(std::clamp(j, 0, n - 1) * n + std::clamp(i, 0, n - 1))];
                    };
                    std::vector<ClipVertex> vertices;
                    for (int cluster = 0; cluster < 600; ++cluster) {
                        const auto near_edge = [&] {
                            switch (pick(3)) {
                                case 0:
                                    return float(pick(n / shadow_summary_tile + 1) * shadow_summary_tile) +
                                           uniform(-2.5f, 2.5f);
                                case 1: return pick(2) ? uniform(-1.0f, 3.0f) : float(n) + uniform(-3.0f, 1.0f);
                                default: return uniform(0.0f, float(n));
                            }
                        };
                        const float cs = near_edge(), ct = near_edge();
                        const float spread = std::array{0.5f, 2.0f, 6.0f}[std::size_t(pick(3))];
                        const float base = texel_at(int(std::floor(cs)), int(std::floor(ct)));
                        const int mode = pick(3);
                        for (int lane = 0; lane < 16; ++lane) {
                            const float ls = cs + uniform(-spread, spread), lt = ct + uniform(-spread, spread);
                            float depth = base;
                            // A third of the clusters all below or all above their texel.
                            switch (mode == 0 ? pick(8) : mode + 2) {
                                case 0: depth = texel_at(int(std::floor(ls)), int(std::floor(lt))); break;
                                case 1: depth = std::nextafter(base, 2.0f); break;
                                case 2: depth = std::nextafter(base, -1.0f); break;
                                case 3: depth = base + 1.0f / 32.0f; break;
                                case 4: depth = base - 1.0f / 32.0f; break;
                                case 5: depth = uniform(-0.1f, 1.1f); break;
                                default: break;
                            }
                            ClipVertex v{};
                            // Depth z_p = depth + bias, so that z_p - bias lands on (or next to) a texel.
                            v.world = {ls / half - 1.0f, 1.0f - lt / half, -(depth + bias)};
                            v.normal = {0.0f, 0.0f, 1.0f};
                            vertices.push_back(v);
                        }
                    }
                    backend.light_vertices(shade, std::span<const ShadeLight>(lights, 1), vertices, {});

                    int wrong = 0;
                    for (std::size_t first = 0; first < vertices.size(); first += 16) {
                        // The summary's decision over this cluster's 16 points (the lane group at width 16).
                        int i0 = n, i1 = -1, j0 = n, j1 = -1;
                        std::vector<std::pair<bool, float>> lanes;
                        for (std::size_t k = first; k < first + 16; ++k) {
                            const glm::vec3 d = vertices[k].world;
                            const float x = (d.x * 1.0f + d.y * 0.0f) + d.z * 0.0f;
                            const float y = (d.x * 0.0f + d.y * 1.0f) + d.z * 0.0f;
                            const float z = -((d.x * 0.0f + d.y * 0.0f) + d.z * 1.0f);
                            const float s = (1.0f + x * m.scale) * half, t = (1.0f - y * m.scale) * half;
                            const bool inside =
                                z >= m.near && z <= m.far && s >= 0.0f && s < float(n) && t >= 0.0f && t < float(n);
                            float want = 1.0f;
                            const float reference = (z - m.near) / (m.far - m.near) - m.bias;
                            if (inside) {
                                const int i = int(std::floor(s)), j = int(std::floor(t)), reach = pcf / 2;
                                int count = 0;
                                for (int dj = -reach; dj <= reach; ++dj)
                                    for (int di = -reach; di <= reach; ++di)
                                        count += texel_at(i + di, j + dj) >= reference;
                                want = float(count) * (1.0f / float(pcf * pcf));
                                i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j), j1 = std::max(j1, j);
                                lanes.push_back({true, reference});
                            }
                            wrong += std::memcmp(&vertices[k].color.x, &want, sizeof want) != 0;
                        }
                        if (lanes.empty()) continue;
                        ++groups;
                        const int reach = pcf / 2, columns = shadow_summary_columns(n);
                        float lo = 2.0f, hi = -1.0f;
                        constexpr int tile = shadow_summary_tile;
                        for (int b = std::max(j0 - reach, 0) / tile; b <= std::min(j1 + reach, n - 1) / tile; ++b)
                            for (int a = std::max(i0 - reach, 0) / tile; a <= std::min(i1 + reach, n - 1) / tile; ++a) {
                                lo = std::min(lo, summary[std::size_t(2 * (b * columns + a))]);
                                hi = std::max(hi, summary[std::size_t(2 * (b * columns + a) + 1)]);
                            }
                        decided += std::all_of(lanes.begin(), lanes.end(),
                                               [&](const auto& l) { return lo >= l.second || !(hi >= l.second); });
                    }
                    CHECK_MESSAGE(wrong == 0, "resolution " << n << ", pcf " << pcf << ", bias " << bias);
                }
        // Both ways through the lookup were taken, often.
        MESSAGE("lane groups of 16: " << groups << ", decided by the summary alone: " << decided);
        CHECK(decided > groups / 20);
        CHECK(groups - decided > groups / 20);
    }

    TEST_CASE("bad shadow settings and casters are refused by begin_frame") {
        const ShadowScene scene;
        Light light = directional_light(64);
        light.shadow.pcf = 4;
        const Light lights[] = {light};
        Renderer renderer(16, 16);
        CHECK_THROWS_WITH_AS(draw(renderer, scene, lights, {}), doctest::Contains("shadow.pcf 4, expected 1, 3 or 5"),
                             Error);
        const Light good[] = {directional_light(64)};
        const std::uint32_t two[] = {0, 1};
        const ShadowCaster partial[] = {
            {MeshView{.positions = scene.plane.positions, .normals = {}, .indices = two, .uvs = {}, .colors = {}},
             glm::mat4(1.0f)}};
        CHECK_THROWS_WITH_AS(draw(renderer, scene, good, partial),
                             doctest::Contains("shadow_casters[0] has index count 2, not a multiple of 3"), Error);
    }
}
