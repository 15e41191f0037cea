// The ISA under test (RASTER_ISA) against the scalar reference: coverage and
// depth bit for bit and colors within 1 per channel, on every test scene and
// on 10^5 random triangles, each rasterized alone into a cleared target by
// both backends (so a coverage difference cannot hide under another
// triangle).
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>
#include <filesystem>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include "isa_under_test.hpp"
#include "pipeline/lighting.hpp"
#include "pipeline/project.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline/render_target.hpp"
#include "pipeline/setup.hpp"
#include "pipeline/setup_lanes.hpp"
#include "pipeline_test_util.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"

namespace fs = std::filesystem;
using namespace raster;
using namespace raster::pipeline;

namespace {

int channel_difference(std::uint32_t a, std::uint32_t b) {
    int worst = 0;
    for (int shift = 0; shift < 32; shift += 8)
        worst = std::max(worst, std::abs(int((a >> shift) & 0xff) - int((b >> shift) & 0xff)));
    return worst;
}

// A point on the unit sphere.
glm::vec3 random_direction(std::mt19937& rng) {
    std::normal_distribution<float> n;
    glm::vec3 d(n(rng), n(rng), n(rng));
    return d / std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
}

// Every light type, for the lighting of both tests below. The spot exponent
// is not an integer (pow).
const Light test_lights[] = {
    {.type = LightType::ambient, .ambient = {0.1f, 0.1f, 0.1f}},
    {.type = LightType::directional, .direction = {-1, -2, -1}, .diffuse = {0.6f, 0.5f, 0.4f}, .specular = {1, 1, 1}},
    {.type = LightType::point,
     .position = {1, 2, 3},
     .diffuse = {0.8f, 0.8f, 0.9f},
     .specular = {1, 1, 1},
     .attenuation = {1.0f, 0.1f, 0.02f}},
    {.type = LightType::spot,
     .position = {-2, 1, 2},
     .direction = {1, -0.5f, -1},
     .diffuse = {0.5f, 0.9f, 0.5f},
     .specular = {0.7f, 0.7f, 0.7f},
     .cutoff_deg = 40.0f,
     .exponent = 7.5f},
};

}  // namespace

TEST_SUITE("backends") {
    TEST_CASE("every test scene renders like the scalar path") {
        const Isa isa = test::isa_under_test();
        CAPTURE(test::isa_name(isa));
        int scenes = 0;
        for (const auto& entry : fs::directory_iterator(fs::path(RASTER_SOURCE_DIR) / "tests/scenes")) {
            if (entry.path().extension() != ".json") continue;
            ++scenes;
            const std::string name = entry.path().stem().string();
            CAPTURE(name);
            const Scene scene = load_scene(entry.path());
            Renderer reference(scene.image.width, scene.image.height, {.isa = Isa::scalar});
            Renderer candidate(scene.image.width, scene.image.height, {.isa = isa});
            draw_scene(reference, scene);
            draw_scene(candidate, scene);
            const Framebuffer& want = reference.framebuffer();
            const Framebuffer& got = candidate.framebuffer();
            const std::size_t pixels = std::size_t(want.width()) * want.height();
            CHECK(candidate.stats().pixels_shaded == reference.stats().pixels_shaded);
            CHECK(std::memcmp(got.depth(), want.depth(), pixels * sizeof(float)) == 0);
            int worst = 0;
            long differing = 0;
            for (std::size_t p = 0; p < pixels; ++p) {
                const int d = channel_difference(got.color()[p], want.color()[p]);
                worst = std::max(worst, d);
                differing += d > 0;
            }
            MESSAGE(test::isa_name(isa) << " " << name << ": " << differing << " pixels differ from scalar, by at most "
                                        << worst);
            CHECK(worst <= 1);
        }
        CHECK(scenes >= 6);
    }

    TEST_CASE("multisampled, every test scene renders like the scalar path: depth and counts exact, colors within 1") {
        const Isa isa = test::isa_under_test();
        CAPTURE(test::isa_name(isa));
        for (const int samples : {4, 16}) {
            CAPTURE(samples);
            for (const auto& entry : fs::directory_iterator(fs::path(RASTER_SOURCE_DIR) / "tests/scenes")) {
                if (entry.path().extension() != ".json") continue;
                CAPTURE(entry.path().stem().string());
                Scene scene = load_scene(entry.path());
                scene.image.background_alpha = 0.25f;
                Renderer reference(scene.image.width, scene.image.height, {.isa = Isa::scalar, .samples = samples});
                Renderer candidate(scene.image.width, scene.image.height, {.isa = isa, .samples = samples});
                draw_scene(reference, scene);
                draw_scene(candidate, scene);
                const Framebuffer& want = reference.framebuffer();
                const Framebuffer& got = candidate.framebuffer();
                const std::size_t pixels = std::size_t(want.width()) * want.height();
                CHECK(candidate.stats().pixels_shaded == reference.stats().pixels_shaded);
                CHECK(std::memcmp(got.depth(), want.depth(), pixels * sizeof(float)) == 0);
                int worst = 0, alpha_differs = 0;
                for (std::size_t p = 0; p < pixels; ++p) {
                    worst = std::max(worst, channel_difference(got.color()[p], want.color()[p]));
                    alpha_differs += (got.color()[p] >> 24) != (want.color()[p] >> 24);
                }
                CHECK(alpha_differs == 0);  // coverage is exact
                CHECK(worst <= 1);
            }
        }
    }

    TEST_CASE(
        "Gouraud vertex lighting, whole and in two parts: each vertex's color within 10^-4 of the scalar reference") {
        const Isa isa = test::isa_under_test();
        CAPTURE(test::isa_name(isa));
        const Backend& candidate = backend_for(isa);
        // Shininesses that are integers (powi) and one that is not (pow).
        std::mt19937 rng(777);
        std::uniform_real_distribution<float> unit(0.0f, 1.0f);
        // 1001 vertices: the last lane-set of every width is partial.
        std::vector<ClipVertex> vertices(1001);
        for (ClipVertex& v : vertices) {
            v.world = glm::vec3(unit(rng) * 4 - 2, unit(rng) * 4 - 2, unit(rng) * 4 - 2);
            v.normal = random_direction(rng);
        }
        float worst = 0.0f;
        int lit = 0, shiny = 0;
        for (const float shininess : {1.0f, 20.0f, 37.5f, 128.0f})
            for (const Reflection reflection : {Reflection::phong, Reflection::blinn_phong})
                for (const bool two_sided : {false, true})
                    for (const bool parts : {false, true}) {
                        const Material material{
                            .diffuse = {0.8f, 0.5f, 0.3f}, .specular = {0.6f, 0.6f, 0.6f}, .shininess = shininess};
                        const RenderOptions options{
                            .shading = Shading::gouraud, .reflection = reflection, .two_sided = two_sided};
                        std::vector<ShadeLight> storage;
                        const ShadeParams shade =
                            make_shade_params(material, test_lights, glm::vec3(0, 0, 4), options, storage);
                        std::vector<ClipVertex> want = vertices, got = vertices;
                        for (ClipVertex& v : got) v.color = glm::vec3(-1.0f);  // every vertex must be written
                        // The split form (a surface draw's): specular apart.
                        std::vector<glm::vec3> want_specular(parts ? vertices.size() : 0);
                        std::vector<glm::vec3> got_specular(want_specular.size(), glm::vec3(-1.0f));
                        light_vertices(shade, shade.lights_in(storage), want, want_specular);
                        candidate.light_vertices(shade, shade.lights_in(storage), got, got_specular);
                        for (std::size_t i = 0; i < vertices.size(); ++i)
                            for (int c = 0; c < 3; ++c) {
                                worst = std::max(worst, std::fabs(got[i].color[c] - want[i].color[c]));
                                lit += want[i].color[c] > 0.2f;
                                if (!parts) continue;
                                worst = std::max(worst, std::fabs(got_specular[i][c] - want_specular[i][c]));
                                shiny += want_specular[i][c] > 0.05f;
                            }
                    }
        MESSAGE(test::isa_name(isa) << ": vertex colors differ from scalar by at most " << worst);
        CHECK(worst <= 1e-4f);  // a fortieth of an 8-bit step
        CHECK(lit > 10000);     // most vertices face some light
        CHECK(shiny > 1000);    // and some have a highlight
    }

    TEST_CASE("vertex transform and projection: every field bit for bit the scalar reference") {
        const Isa isa = test::isa_under_test();
        CAPTURE(test::isa_name(isa));
        const Backend& candidate = backend_for(isa);
        constexpr int w = 300, h = 200;
        const GuardBand guard(w, h);
        const Viewport viewport{w, h};
        // A projection that passes a position (x, y, v) on as clip (x, y,
        // 0.7 v + 0.1, v): so the test picks clip x, y and w exactly, on and
        // beside every plane, the guard band's included (g w rounded and its
        // neighbours, where lanes fall back to the reference outcode).
        const glm::mat4 model = glm::mat4(glm::vec4(1.5f, 0.2f, 0, 0), glm::vec4(-0.3f, 0.8f, 0.1f, 0),
                                          glm::vec4(0, 0.4f, 2.5f, 0), glm::vec4(3, -1, 0.5f, 1));
        VertexTransform xf(model, glm::mat4(1.0f));
        xf.view_projection =
            glm::mat4(glm::vec4(1, 0, 0, 0), glm::vec4(0, 1, 0, 0), glm::vec4(0, 0, 0.7f, 1), glm::vec4(0, 0, 0.1f, 0));
        constexpr float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
        std::mt19937 rng(99);
        std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
        Mesh mesh;
        const auto add = [&](float x, float y, float v) { mesh.positions.push_back({x, y, v}); };
        for (const float v : {1.0f, 3.7f, 1e-3f, 1e-30f, 1e-40f, 2e38f, 0.0f, -0.0f, -2.0f, inf, nan})
            for (const float g : {guard.x, guard.y, 1.0f})
                for (const float sign : {1.0f, -1.0f}) {
                    const float edge = sign * g * v;
                    for (const float x : {edge, std::nextafter(edge, inf), std::nextafter(edge, -inf)}) {
                        add(x, 0.5f * v, v);
                        add(0.25f * v, x, v);
                    }
                }
        for (int i = 0; i < 3000; ++i) {
            const float v = i % 3 == 0 ? std::ldexp(unit(rng), -(i % 40)) : 1.0f + 10.0f * std::fabs(unit(rng));
            const float spread = i % 5 == 0 ? 3000.0f : 1.2f;
            add(spread * v * unit(rng), spread * v * unit(rng), v);
        }
        for (const bool normals : {true, false}) {
            CAPTURE(normals);
            mesh.normals.clear();
            if (normals)
                for (std::size_t i = 0; i < mesh.positions.size(); ++i)
                    mesh.normals.push_back(i % 97 == 0 ? glm::vec3(0.0f) : random_direction(rng));
            const std::size_t n = mesh.positions.size();
            std::vector<ClipVertex> want(n), got(n);
            std::vector<ProjectedVertex> want_p(n), got_p(n);
            std::memset(got.data(), 0xff, n * sizeof(ClipVertex));  // every field must be written
            // Ranges as the renderer's work items cut them, and ragged ones.
            for (const auto& [lo, hi] : {std::pair<std::size_t, std::size_t>{0, 5}, {5, 1000}, {1000, n}}) {
                transform_project_vertices(mesh, xf, viewport, guard, lo, hi, want, want_p);
                candidate.transform_project(mesh, xf, viewport, guard, lo, hi, got, got_p);
            }
            int placed = 0, clipped = 0;
            for (std::size_t i = 0; i < n; ++i) {
                CAPTURE(i);
                CHECK(std::memcmp(&got[i], &want[i], sizeof(ClipVertex)) == 0);
                CHECK(got_p[i].code == want_p[i].code);
                if ((want_p[i].code & (vertex_no_window | vertex_not_finite)) != 0) continue;
                ++placed;
                clipped += (want_p[i].code & outcode_clip_bits) != 0;
                CHECK(got_p[i].window.x == want_p[i].window.x);
                CHECK(got_p[i].window.y == want_p[i].window.y);
                CHECK(std::memcmp(&got_p[i].window.z, &want_p[i].window.z, sizeof(float)) == 0);
                CHECK(std::memcmp(&got_p[i].window.inv_w, &want_p[i].window.inv_w, sizeof(float)) == 0);
            }
            CHECK(placed > 1500);
            CHECK(clipped > 300);
        }
    }

    TEST_CASE("10^5 random triangles: same coverage and depth as scalar, colors within 1") {
        const Isa isa = test::isa_under_test();
        CAPTURE(test::isa_name(isa));
        constexpr int size = 128;
        constexpr int triangle_count = 100000;
        const Backend& reference = backend_for(Isa::scalar);
        const Backend& candidate = backend_for(isa);

        // One draw per shading mode; Phong lights cover every light type and
        // both reflection models, sRGB on for half of them. The shininess is
        // an integer (powi).
        const Material material{.diffuse = {0.8f, 0.5f, 0.3f}, .specular = {0.6f, 0.6f, 0.6f}, .shininess = 40.0f};
        std::vector<ShadeLight> storage;
        storage.reserve(16);
        std::vector<DrawRecord> draws;
        const struct {
            Shading shading;
            Reflection reflection;
            bool srgb, two_sided;
        } modes[] = {{Shading::flat, Reflection::phong, false, false},
                     {Shading::gouraud, Reflection::phong, true, false},
                     {Shading::phong, Reflection::phong, false, false},
                     {Shading::phong, Reflection::blinn_phong, true, true},
                     {Shading::phong, Reflection::lambert, false, false}};
        for (const auto& m : modes) {
            const RenderOptions options{.shading = m.shading,
                                        .reflection = m.reflection,
                                        .two_sided = m.two_sided,
                                        .cull = Cull::none,
                                        .srgb = m.srgb};
            draws.push_back(
                {make_shade_params(material, test_lights, glm::vec3(0, 0, 4), options, storage), m.shading, m.srgb});
        }

        RenderTarget want, got;
        want.resize(size, size);
        got.resize(size, size);
        want.clear(0u, 1.0f);
        got.clear(0u, 1.0f);

        std::mt19937 rng(12345);
        std::uniform_real_distribution<float> unit(0.0f, 1.0f);
        long tested = 0, pixels = 0, coverage_bad = 0, depth_bad = 0, color_differing = 0;
        int worst_color = 0;
        for (int n = 0; tested < triangle_count; ++n) {
            // Size log-uniform from 1/4 pixel to twice the image, centers
            // reaching past every side, every orientation and both windings.
            const float radius = 0.25f * std::exp2(unit(rng) * std::log2(8.0f * size));
            const float cx = -0.25f * size + 1.5f * size * unit(rng), cy = -0.25f * size + 1.5f * size * unit(rng);
            pipeline::ClipVertex v[3];
            for (auto& vertex : v) {
                const float angle = 6.2831853f * unit(rng), r = radius * (0.2f + 0.8f * unit(rng));
                const double x = std::round((cx + r * std::cos(angle)) * 256.0) / 256.0;
                const double y = std::round((cy + r * std::sin(angle)) * 256.0) / 256.0;
                vertex = test::window_vertex(x, y, unit(rng), size, size, 0.5 + 2.0 * unit(rng));
                vertex.world = glm::vec3(unit(rng) * 2 - 1, unit(rng) * 2 - 1, unit(rng) * 2 - 1);
                vertex.normal = random_direction(rng);
                vertex.color = glm::vec3(unit(rng), unit(rng), unit(rng));
            }
            const auto draw = std::uint32_t(n % 10 < 6 ? 0 : 1 + n % 4);
            SetupTriangle t;
            // Those outside the image or of zero area are culled; draw more.
            if (!setup_triangle(v[0], v[1], v[2], {size, size}, Cull::none, draws[draw].shading,
                                glm::vec3(unit(rng), unit(rng), unit(rng)), draw, t))
                continue;
            ++tested;
            const std::uint32_t index = 0;
            const TileWork want_work{0, 0, size, size, size, size, {&index, 1}, &t, draws.data(), storage, &want};
            TileWork got_work = want_work;
            got_work.target = &got;
            const std::uint64_t want_shaded = reference.rasterize_tile(want_work);
            const std::uint64_t got_shaded = candidate.rasterize_tile(got_work);
            coverage_bad += got_shaded != want_shaded;
            pixels += long(want_shaded);
            for (int y = t.min_y; y <= t.max_y; ++y) {
                for (int x = t.min_x; x <= t.max_x; ++x) {
                    float& wd = test::target_depth(want, x, y);
                    float& gd = test::target_depth(got, x, y);
                    std::uint32_t& wc = test::target_color(want, x, y);
                    std::uint32_t& gc = test::target_color(got, x, y);
                    coverage_bad += (wd != 1.0f) != (gd != 1.0f);
                    depth_bad += std::memcmp(&wd, &gd, sizeof(float)) != 0;
                    const int d = channel_difference(wc, gc);
                    worst_color = std::max(worst_color, d);
                    color_differing += d > 0;
                    wd = gd = 1.0f;
                    wc = gc = 0u;
                }
            }
        }
        MESSAGE(test::isa_name(isa) << ": " << tested << " triangles, " << pixels << " pixels shaded; " << coverage_bad
                                    << " coverage and " << depth_bad << " depth mismatches; " << color_differing
                                    << " pixels differ in color, by at most " << worst_color);
        CHECK(coverage_bad == 0);
        CHECK(depth_bad == 0);
        CHECK(worst_color <= 1);
    }

    TEST_CASE("setup over lanes: each triangle culled or set up as the reference, bit for bit") {
        const Isa isa = test::isa_under_test();
        CAPTURE(test::isa_name(isa));
        const SetupGroupLanes lanes = backend_for(isa).setup_group;
        if (lanes == nullptr) {
            MESSAGE("the scalar backend sets up one triangle at a time: it is the reference");
            return;
        }
        constexpr int w = 1000, h = 700;
        std::mt19937 rng(5);
        std::uniform_real_distribution<float> unit(0.0f, 1.0f);
        std::uniform_int_distribution<std::int32_t> x_at(-50 * 256, 1050 * 256), y_at(-50 * 256, 750 * 256),
            near(-3, 3);
        // Vertices in triangles of three: random corners, then a second and
        // third corner at an extent drawn around the lanes' limits (2^15
        // sub-pixels, a doubled area of 2^24), on the sub-pixel grid's
        // pixel lines (edges on sample rows: the fill rule's ties) or
        // repeated (zero area), some with an outcode or no window.
        std::vector<ProjectedVertex> projected;
        std::vector<ClipVertex> vertices;
        const std::int32_t extents[] = {100, 400, 700, 1024, 2500, 4000, 12000, 32767, 32768, 70000};
        for (int t = 0; t < 20000; ++t) {
            const std::int32_t reach = extents[t % 10] + (t % 7 == 0 ? near(rng) : 0);
            std::uniform_int_distribution<std::int32_t> offset(-reach, reach);
            const std::int32_t x = x_at(rng), y = y_at(rng);
            std::int32_t corner[3][2] = {
                {x, y}, {x + offset(rng), y + offset(rng)}, {x + offset(rng), y + offset(rng)}};
            if (t % 11 == 0)
                for (auto& c : corner) c[1] &= ~255;  // on a pixel row
            if (t % 13 == 0) corner[2][0] = corner[1][0];
            if (t % 17 == 0) std::memcpy(corner[2], corner[1], sizeof corner[1]);
            for (int k = 0; k < 3; ++k) {
                ProjectedVertex p{{corner[k][0], corner[k][1], unit(rng), 0.1f + unit(rng)}, 0};
                if (t % 19 == k) p.code = 1u << (t % 6);  // a plane it is outside
                if (t % 23 == k) p.code = vertex_no_window;
                if (t % 29 == k) p.code = vertex_not_finite;
                if (t % 31 == 0) p.code |= 1u << 7;  // outside one side, all three
                projected.push_back(p);
                ClipVertex v{};
                for (int c = 0; c < 3; ++c) {
                    v.world[c] = 4.0f * unit(rng) - 2.0f;
                    v.normal[c] = unit(rng);
                    v.color[c] = unit(rng);
                }
                vertices.push_back(v);
            }
        }
        // The triangles in shuffled order, so that the corners of a
        // triangle are not consecutive vertices.
        const std::uint32_t triangle_count = std::uint32_t(vertices.size() / 3);
        std::vector<std::uint32_t> order(triangle_count);
        for (std::uint32_t t = 0; t < triangle_count; ++t) order[t] = t;
        std::shuffle(order.begin(), order.end(), rng);
        std::vector<std::uint32_t> indices;
        for (const std::uint32_t t : order)
            for (std::uint32_t k = 0; k < 3; ++k) indices.push_back(3 * t + (t % 5 == 0 ? 2 - k : k));

        long set_up = 0, rejected = 0, referred = 0, mismatched = 0;
        for (const Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
            for (const Cull cull : {Cull::none, Cull::back, Cull::front}) {
                for (const std::int32_t reach : {0, 96}) {
                    CAPTURE(int(shading));
                    CAPTURE(int(cull));
                    CAPTURE(reach);
                    const Viewport viewport{w, h, reach};
                    const LaneDraw draw{vertices, projected, viewport, cull, shading, 7};
                    SetupGroup group;
                    SetupTriangle triangles[SetupGroup::size];
                    // Groups of 16, 15 and 14 triangles, so that some are partial.
                    for (std::uint32_t first = 0, step = 0; first < triangle_count; ++step) {
                        const int count =
                            int(std::min<std::uint32_t>(SetupGroup::size - step % 3, triangle_count - first));
                        lanes(draw, indices.data() + 3 * std::size_t(first), count, group, triangles);
                        CHECK((group.set_up & group.rejected) == 0);
                        for (int k = 0; k < count; ++k) {
                            const std::uint32_t* index = indices.data() + 3 * (std::size_t(first) + std::size_t(k));
                            const ProjectedVertex& a = projected[index[0]];
                            const ProjectedVertex& b = projected[index[1]];
                            const ProjectedVertex& c = projected[index[2]];
                            const std::uint32_t any = a.code | b.code | c.code;
                            // assemble_triangles' reference order.
                            const bool early = (any & vertex_not_finite) || (a.code & b.code & c.code);
                            const bool clipped = !early && (any & outcode_clip_bits);
                            const bool windowed = !early && !clipped && !(any & vertex_no_window);
                            SetupTriangle want;
                            std::int64_t area = 0;
                            const bool placed =
                                windowed && place_triangle(a.window, b.window, c.window, viewport, cull, area, want);
                            const bool got_set_up = (group.set_up >> k & 1) != 0;
                            const bool got_rejected = (group.rejected >> k & 1) != 0;
                            set_up += got_set_up;
                            rejected += got_rejected;
                            if (got_rejected) {
                                mismatched += placed || clipped;
                                continue;
                            }
                            if (!got_set_up) {
                                // Left to the reference: clipped, or past the lanes' range.
                                ++referred;
                                const auto extent = [](std::int32_t p, std::int32_t q, std::int32_t r) {
                                    return std::max({p, q, r}) - std::min({p, q, r});
                                };
                                const std::int64_t doubled =
                                    std::int64_t(b.window.x - a.window.x) * (c.window.y - a.window.y) -
                                    std::int64_t(c.window.x - a.window.x) * (b.window.y - a.window.y);
                                const bool large = extent(a.window.x, b.window.x, c.window.x) >= 32768 ||
                                                   extent(a.window.y, b.window.y, c.window.y) >= 32768 ||
                                                   std::abs(doubled) >= (1 << 24);
                                mismatched += !(clipped || (windowed && large));
                                continue;
                            }
                            if (!placed) {
                                ++mismatched;
                                continue;
                            }
                            const TriangleSources sources{
                                {&vertices[index[0]], &vertices[index[1]], &vertices[index[2]]}};
                            finish_setup(a.window, b.window, c.window, sources, area, shading, glm::vec3(0.0f), 7,
                                         want);
                            const SetupTriangle& got = triangles[std::popcount(group.set_up & ((1u << k) - 1))];
                            // Flat shading's color is assembly's, lit at the point below.
                            const int used = shading == Shading::flat      ? 0
                                             : shading == Shading::gouraud ? 9
                                                                           : attribute_floats;
                            bool same = std::memcmp(&got, &want, offsetof(SetupTriangle, attributes)) == 0 &&
                                        std::memcmp(got.attributes, want.attributes, sizeof(float) * used) == 0 &&
                                        std::memcmp(got.edge_fraction, want.edge_fraction, 3) == 0 &&
                                        got.small_extent == want.small_extent &&
                                        ((group.front >> k & 1) != 0) == (area < 0);
                            if (shading == Shading::flat) {
                                // assemble.cpp's flat_point.
                                const glm::vec3 &p0 = vertices[index[0]].world, &p1 = vertices[index[1]].world,
                                                &p2 = vertices[index[2]].world;
                                const glm::vec3 centroid = (p0 + p1 + p2) / 3.0f;
                                const glm::vec3 normal = glm::normalize(glm::cross(p1 - p0, p2 - p0));
                                same = same && std::memcmp(&group.world[k], &centroid, sizeof centroid) == 0 &&
                                       std::memcmp(&group.normal[k], &normal, sizeof normal) == 0;
                            }
                            mismatched += !same;
                        }
                        first += std::uint32_t(count);
                    }
                }
            }
        }
        MESSAGE(test::isa_name(isa) << ": " << set_up << " set up on lanes, " << rejected << " rejected, " << referred
                                    << " left to the reference, " << mismatched << " mismatched");
        CHECK(mismatched == 0);
        // Each outcome is exercised.
        CHECK(set_up > 50000);
        CHECK(rejected > 50000);
        CHECK(referred > 20000);
    }
}
