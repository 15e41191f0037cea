// Hostile geometry (issue 7): every input below must give a correct or an
// empty result, never a crash, a hang or undefined behaviour (the asan preset
// runs this file under ASan + UBSan). Where clip-space values must be exact
// (w = 0, the near plane, slivers on the sub-pixel grid) the stages are
// driven directly, as a renderer does for one draw; the rest goes through
// Renderer. Each test checks what was drawn, not only that nothing crashed.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <doctest/doctest.h>
#include <glm/vec4.hpp>
#include <malloc.h>

#include "pipeline/bin.hpp"
#include "pipeline/clip.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline_test_util.hpp"
#include "raster/error.hpp"
#include "raster/renderer.hpp"

using namespace raster;
using namespace raster::pipeline;

namespace {

constexpr float not_a_number = std::numeric_limits<float>::quiet_NaN();
constexpr float inf = std::numeric_limits<float>::infinity();
constexpr std::uint32_t background = 0xff000000u;  // opaque black, what pack_background gives for 0
constexpr std::uint32_t white = 0xffffffffu;

using ClipTriangle = std::array<glm::vec4, 3>;

// Clip -> setup -> bin -> rasterize over clip-space triangles, flat white,
// no culling, into a target cleared to black at depth 1.
class Stages {
public:
    Stages(int width, int height) : width_(width), height_(height), guard_(width, height) {
        target_.resize(width, height);
        target_.clear(background, 1.0f);
        bins_.resize(width, height);
        draw_.shading = Shading::flat;
    }

    // Returns the pixels that passed the depth test.
    std::uint64_t draw(const std::vector<ClipTriangle>& triangles) {
        setup_.clear();
        setup_.reserve(triangles.size() * (max_clipped_vertices - 2));
        ClipPolygon polygon;
        for (const ClipTriangle& t : triangles) {
            ClipVertex a{}, b{}, c{};
            a.clip = t[0];
            b.clip = t[1];
            c.clip = t[2];
            switch (clip_triangle(a, b, c, guard_, polygon)) {
                case ClipResult::outside: break;
                case ClipResult::inside: add(a, b, c); break;
                case ClipResult::clipped:
                    ++clipped;
                    for (int k = 1; k + 1 < polygon.count; ++k)
                        add(polygon.vertices[0], polygon.vertices[k], polygon.vertices[k + 1]);
                    break;
            }
        }
        bins_.build(setup_);
        std::uint64_t shaded = 0;
        for (int ty = 0; ty < bins_.tiles_y(); ++ty)
            for (int tx = 0; tx < bins_.tiles_x(); ++tx) {
                const TileWork work{tx * tile_size,
                                    ty * tile_size,
                                    std::min(width_, (tx + 1) * tile_size),
                                    std::min(height_, (ty + 1) * tile_size),
                                    width_,
                                    height_,
                                    bins_.tile(ty * bins_.tiles_x() + tx),
                                    setup_.data(),
                                    &draw_,
                                    {},
                                    &target_};
                shaded += backend_for(Isa::automatic).rasterize_tile(work);
            }
        return shaded;
    }

    bool covered(int x, int y) { return test::target_color(target_, x, y) == white; }
    float depth(int x, int y) { return test::target_depth(target_, x, y); }

    // Every pixel's depth is in [0, 1] and its color one of the two written.
    void check_valid() {
        for (int y = 0; y < height_; ++y)
            for (int x = 0; x < width_; ++x) {
                CAPTURE(x);
                CAPTURE(y);
                REQUIRE((depth(x, y) >= 0.0f && depth(x, y) <= 1.0f));
                REQUIRE((covered(x, y) || test::target_color(target_, x, y) == background));
            }
    }

    int set_up = 0;   // triangles that reached the rasterizer
    int clipped = 0;  // triangles a plane cut

private:
    void add(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
        SetupTriangle& t = setup_.emplace_back();
        if (!setup_triangle(a, b, c, {width_, height_}, Cull::none, Shading::flat, glm::vec3(1.0f), 0, t)) {
            setup_.pop_back();
            return;
        }
        ++set_up;
    }

    int width_, height_;
    GuardBand guard_;
    RenderTarget target_;
    Bins bins_;
    DrawRecord draw_;
    std::vector<SetupTriangle> setup_;
};

// Window position (x, y) at depth z in a size x size image, as a clip vertex
// with w = 1 (exact for sizes that are powers of two, pipeline_test_util.hpp).
glm::vec4 at(double x, double y, int size, double z = 0.5) { return test::window_vertex(x, y, z, size, size).clip; }

// The scene-side tests look down -Z from the origin: world (x, y, -d) is in
// front of the eye at distance d, and w = -z_view exactly.
FrameSetup look_down_z(std::span<const Light> lights = {}) {
    FrameSetup setup;
    setup.camera.eye = glm::vec3(0.0f);
    setup.camera.target = {0.0f, 0.0f, -1.0f};
    setup.camera.fov_y_deg = 90.0f;
    setup.camera.near_plane = 0.5f;
    setup.camera.far_plane = 100.0f;
    setup.lights = lights;
    setup.options.cull = Cull::none;
    return setup;
}

Mesh triangles(const std::vector<glm::vec3>& positions) {
    Mesh mesh;
    mesh.positions = positions;
    for (std::uint32_t i = 0; i < positions.size(); ++i) mesh.indices.push_back(i);
    return mesh;
}

// Renders `mesh` (emissive white, so every covered pixel is white) into a
// fresh renderer and returns the renderer.
Renderer render(int width, int height, const Mesh& mesh, const FrameSetup& setup = look_down_z()) {
    Renderer renderer(width, height);
    Material white_material;
    white_material.emission = glm::vec3(1.0f);
    renderer.begin_frame(setup);
    renderer.draw(mesh, white_material, glm::mat4(1.0f));
    renderer.end_frame();
    return renderer;
}

std::vector<std::uint32_t> pixels(const Framebuffer& fb) {
    return {fb.color(), fb.color() + std::size_t(fb.width()) * fb.height()};
}

std::size_t count_white(const Framebuffer& fb) {
    return std::size_t(std::count(fb.color(), fb.color() + std::size_t(fb.width()) * fb.height(), white));
}

void check_depth_valid(const Framebuffer& fb) {
    const std::size_t n = std::size_t(fb.width()) * fb.height();
    for (std::size_t i = 0; i < n; ++i) {
        CAPTURE(i);
        REQUIRE((fb.depth()[i] >= 0.0f && fb.depth()[i] <= 1.0f));
    }
}

}  // namespace

TEST_SUITE("hostile") {
    TEST_CASE("a vertex with w exactly 0 is a point at infinity: the triangle becomes a strip") {
        // (0, 1, 0, 0) is the direction +y at infinity; edges from a and b run
        // straight up at x_ndc = -0.5 and 0.5, so the visible part is the
        // rectangle x in [16, 48], y in [0, 48] of a 64 x 64 image.
        constexpr int size = 64;
        const glm::vec4 a = at(16, 48, size), b = at(48, 48, size);
        Stages stages(size, size);
        CHECK(stages.draw({{a, b, glm::vec4(0.0f, 1.0f, 0.0f, 0.0f)}}) == 32 * 48);
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                CAPTURE(x);
                CAPTURE(y);
                CHECK(stages.covered(x, y) == (x >= 16 && x < 48 && y < 48));
            }
        stages.check_valid();
    }

    TEST_CASE("w slightly negative: the near plane keeps what is in front of the eye") {
        constexpr int size = 64;
        const glm::vec4 a = at(16, 48, size), b = at(48, 48, size);
        for (const float w : {-0.0f, -std::numeric_limits<float>::denorm_min(), -1e-30f, -1e-7f, -1e-3f}) {
            CAPTURE(w);
            Stages stages(size, size);
            // Behind the eye the vertex is past the near plane (z + w < 0), so the
            // edges to it are cut just in front of the eye, where they are nearly
            // the strip above: a column either side at most.
            const std::uint64_t shaded = stages.draw({{a, b, glm::vec4(0.0f, 1.0f, 0.0f, w)}});
            CHECK(shaded <= 34u * 48u);
            CHECK(shaded >= 30u * 48u);
            for (int y = 0; y < size; ++y)
                for (int x = 0; x < size; ++x)
                    if (stages.covered(x, y)) {
                        CAPTURE(x);
                        CAPTURE(y);
                        CHECK((x >= 15 && x < 49 && y < 48));
                    }
            stages.check_valid();
        }
        SUBCASE("every vertex at w <= 0 draws nothing") {
            Stages stages(size, size);
            CHECK(stages.draw({{glm::vec4(0, 0, 0, 0), glm::vec4(1, 0, 0, 0), glm::vec4(0, 1, 0, 0)},
                               {glm::vec4(-1, -1, 0, -1e-7f), glm::vec4(1, -1, 0, -1e-7f), glm::vec4(0, 1, 0, -1e-7f)},
                               {glm::vec4(0, 0, -1, -1), glm::vec4(1, 0, -1, -1), glm::vec4(0, 1, -1, -1)}}) == 0);
            stages.check_valid();
        }
    }

    TEST_CASE("a triangle grazing the near plane is drawn whole; one crossing it is cut to its front part") {
        constexpr int size = 64;
        const glm::vec4 a = at(8, 56, size), b = at(56, 56, size), c = at(32, 8, size);
        Stages whole(size, size);
        const std::uint64_t full = whole.draw({{a, b, c}});
        REQUIRE(full > 0);

        SUBCASE("a vertex on the plane (z = -w, depth 0)") {
            Stages stages(size, size);
            CHECK(stages.draw({{glm::vec4(a.x, a.y, -a.w, a.w), b, c}}) == full);
            CHECK(stages.clipped == 0);
            CHECK(stages.depth(9, 54) < 0.1f);
            stages.check_valid();
        }
        SUBCASE("an edge on the plane") {
            Stages stages(size, size);
            CHECK(stages.draw({{glm::vec4(a.x, a.y, -a.w, a.w), glm::vec4(b.x, b.y, -b.w, b.w), c}}) == full);
            stages.check_valid();
        }
        SUBCASE("the whole triangle in the plane") {
            Stages stages(size, size);
            CHECK(stages.draw({{glm::vec4(a.x, a.y, -a.w, a.w), glm::vec4(b.x, b.y, -b.w, b.w),
                                glm::vec4(c.x, c.y, -c.w, c.w)}}) == full);
            for (int y = 0; y < size; ++y)
                for (int x = 0; x < size; ++x)
                    if (stages.covered(x, y)) CHECK(stages.depth(x, y) == 0.0f);
            stages.check_valid();
        }
        SUBCASE("crossing: only pixels of the whole triangle, at depth near 0 along the cut") {
            Stages stages(size, size);
            // Depth 0.5 at b and c (z = 0), z = -3w at a: the plane cuts both edges
            // from a a third of the way along.
            const std::uint64_t shaded = stages.draw({{glm::vec4(a.x, a.y, -3 * a.w, a.w), b, c}});
            CHECK(stages.clipped == 1);
            CHECK(shaded > 0);
            CHECK(shaded < full);
            for (int y = 0; y < size; ++y)
                for (int x = 0; x < size; ++x)
                    if (stages.covered(x, y)) {
                        CAPTURE(x);
                        CAPTURE(y);
                        CHECK(whole.covered(x, y));
                    }
            stages.check_valid();
        }
    }

    TEST_CASE("depth stays within [0, 1] where the plane equation rounds below 0") {
        // Found by fuzz_geometry (fuzz/corpus/geometry/regression_depth_below_0):
        // a triangle almost in the near plane, depth 0 at two vertices and 5e-7
        // at the third, evaluated -5.9e-15 at pixel (15, 31), inside it. Depth is
        // clamped to [0, 1] before the test, as D3D10 does.
        constexpr int size = 64;
        Stages stages(size, size);
        CHECK(stages.draw({{at(29.31640625, 28.44140625, size, 5.0663948059082031e-07),
                            at(15.2734375, 50.046875, size, 0.0), at(15.61328125, 22.2265625, size, 0.0)}}) > 0);
        CHECK(stages.covered(15, 31));
        CHECK(stages.depth(15, 31) == 0.0f);
        stages.check_valid();
    }

    TEST_CASE("long slivers cover exactly the pixel centers inside them") {
        constexpr int size = 64;
        constexpr double thin = 1.0 / 256;  // one sub-pixel step either side of row 10's centers
        SUBCASE("a 1/128-pixel-thin rectangle across the image, split along its diagonal") {
            for (const double reach : {0.0, 16000.0}) {
                CAPTURE(reach);
                const double x0 = 0.25 - reach, x1 = 63.75 + reach, y0 = 10.5 - thin, y1 = 10.5 + thin;
                Stages stages(size, size);
                const std::uint64_t shaded = stages.draw({{at(x0, y0, size), at(x1, y0, size), at(x1, y1, size)},
                                                          {at(x0, y0, size), at(x1, y1, size), at(x0, y1, size)}});
                // Row 10 exactly once (watertight: the depth test would reject a
                // second cover, so shaded counts distinct pixels only if there is
                // none; covered() then shows which).
                CHECK(shaded == size);
                for (int y = 0; y < size; ++y)
                    for (int x = 0; x < size; ++x) CHECK(stages.covered(x, y) == (y == 10));
                stages.check_valid();
            }
        }
        SUBCASE("a sliver between two rows of centers covers nothing") {
            Stages stages(size, size);
            CHECK(stages.draw({{at(0.25, 10.75, size), at(63.75, 10.75, size), at(63.75, 10.75 + thin, size)}}) == 0);
            stages.check_valid();
        }
    }

    TEST_CASE("zero-area and repeated-vertex triangles draw nothing") {
        constexpr int size = 64;
        const glm::vec4 a = at(8, 8, size), b = at(40, 20, size), mid = at(24, 14, size);
        Stages stages(size, size);
        CHECK(stages.draw({{a, a, a}, {a, a, b}, {a, b, a}, {a, mid, b}, {b, mid, a}}) == 0);
        CHECK(stages.set_up == 0);
        stages.check_valid();
    }

    TEST_CASE("clip coordinates of 1e30, NaN and Inf: clipped to the guard band or dropped") {
        constexpr int size = 64;
        const glm::vec4 a = at(16, 48, size), b = at(48, 48, size);
        SUBCASE("1e30 up the diagonal draws what a far but moderate vertex does") {
            Stages huge(size, size), moderate(size, size);
            huge.draw({{a, b, glm::vec4(1e30f, 1e30f, 0.0f, 1.0f)}});
            moderate.draw({{a, b, glm::vec4(1e6f, 1e6f, 0.0f, 1.0f)}});
            CHECK(huge.clipped == 1);
            int differ = 0;
            for (int y = 0; y < size; ++y)
                for (int x = 0; x < size; ++x) differ += huge.covered(x, y) != moderate.covered(x, y);
            CHECK(differ <= 2);
            CHECK(huge.covered(40, 30));
            huge.check_valid();
        }
        SUBCASE("a whole triangle of 1e30 and w = 1e30 lands where its small copy does") {
            Stages scaled(size, size), plain(size, size);
            const float s = 1e30f;
            CHECK(scaled.draw({{a * s, b * s, at(32, 8, size) * s}}) == plain.draw({{a, b, at(32, 8, size)}}));
            scaled.check_valid();
        }
        SUBCASE("NaN and Inf anywhere draw nothing") {
            for (const float bad : {not_a_number, inf, -inf}) {
                CAPTURE(bad);
                for (int component = 0; component < 4; ++component) {
                    CAPTURE(component);
                    glm::vec4 c = at(32, 8, size);
                    c[component] = bad;
                    Stages stages(size, size);
                    CHECK(stages.draw({{a, b, c}}) == 0);
                    stages.check_valid();
                }
            }
        }
    }

    TEST_CASE("Renderer: triangles with a NaN or Inf position are dropped, the others drawn unchanged") {
        const Mesh good = triangles({{-1, -1, -2}, {1, -1, -2}, {0, 1, -2}});
        Mesh hostile = good;
        const std::vector<glm::vec3> bad = {{not_a_number, 0, -2}, {inf, 0, -2}, {0, -inf, -2}, {0, 0, not_a_number}};
        for (const glm::vec3& p : bad) {
            const std::uint32_t first = std::uint32_t(hostile.positions.size());
            hostile.positions.insert(hostile.positions.end(), {p, {1, -1, -2}, {0, 1, -2}});
            hostile.indices.insert(hostile.indices.end(), {first, first + 1, first + 2});
        }
        for (const Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
            CAPTURE(int(shading));
            FrameSetup setup = look_down_z();
            setup.options.shading = shading;
            const Renderer expected = render(48, 32, good, setup);
            const Renderer actual = render(48, 32, hostile, setup);
            CHECK(count_white(expected.framebuffer()) > 0);
            CHECK(pixels(actual.framebuffer()) == pixels(expected.framebuffer()));
            CHECK(actual.stats().triangles_in == 1 + bad.size());
            CHECK(actual.stats().triangles_culled == bad.size());
            CHECK(actual.stats().triangles_drawn == expected.stats().triangles_drawn);
            check_depth_valid(actual.framebuffer());
        }
    }

    TEST_CASE("Renderer: a vertex at 1e30 is clipped and drawn as a far but moderate one would be") {
        // Seen from the other two vertices, (1e30, 1e30, -1e30) and (1e6, 1e6,
        // -1e6) lie in the same direction to within 1e-6, so the edges towards
        // them cross the image on the same pixel centers but for rounding.
        const glm::vec3 a{-1, -1, -2}, b{1, -1, -2};
        const Renderer huge = render(64, 64, triangles({a, b, {1e30f, 1e30f, -1e30f}}));
        const Renderer moderate = render(64, 64, triangles({a, b, {1e6f, 1e6f, -1e6f}}));
        CHECK(huge.stats().triangles_clipped == 1);
        CHECK(count_white(huge.framebuffer()) > 64);
        const std::vector<std::uint32_t> h = pixels(huge.framebuffer()), m = pixels(moderate.framebuffer());
        int differ = 0;
        for (std::size_t i = 0; i < h.size(); ++i) differ += (h[i] == white) != (m[i] == white);
        CHECK(differ <= 2);
        check_depth_valid(huge.framebuffer());
        SUBCASE("behind the eye, near float's largest value") {
            const Renderer behind = render(64, 64, triangles({a, b, {-3e38f, 3e38f, 3e38f}}));
            CHECK(behind.stats().triangles_clipped == 1);
            check_depth_valid(behind.framebuffer());
        }
    }

    TEST_CASE("Renderer: a vertex at w = 0 or just behind the eye, through the camera") {
        // w = -z_view exactly: z = 0 is the eye plane, z = 1e-7 just behind it.
        for (const float z : {0.0f, 1e-7f, 1e-30f}) {
            CAPTURE(z);
            const Renderer r = render(64, 64, triangles({{-1, -1, -2}, {1, -1, -2}, {0, 1, z}}));
            // The near plane (0.5) cuts the edges to that vertex; what is left is
            // a trapezoid from the bottom edge up to where the edges cross it.
            CHECK(r.stats().triangles_clipped == 1);
            CHECK(count_white(r.framebuffer()) > 0);
            check_depth_valid(r.framebuffer());
        }
    }

    TEST_CASE("Renderer: hostile cameras and light values give an image, never a crash") {
        const Mesh mesh = triangles({{-1, -1, -2}, {1, -1, -2}, {0, 1, -2}});
        Light lights[2];
        lights[0] = {.type = LightType::point,
                     .position = {0, 0, 0},
                     .diffuse = {not_a_number, inf, 1},
                     .specular = {1, 1, 1},
                     .attenuation = {0, 0, 0}};
        lights[1] = {.type = LightType::spot,
                     .position = {1e30f, 0, 0},
                     .direction = {0, 0, 0},
                     .diffuse = {1, 1, 1},
                     .cutoff_deg = not_a_number,
                     .exponent = inf};
        std::vector<FrameSetup> setups;
        for (int k = 0; k < 10; ++k) setups.push_back(look_down_z(lights));
        setups[0].camera.target = setups[0].camera.eye;  // no view direction
        setups[1].camera.fov_y_deg = 0.0f;
        setups[2].camera.fov_y_deg = 180.0f;
        setups[3].camera.near_plane = 0.0f;
        setups[4].camera.far_plane = setups[4].camera.near_plane;
        setups[5].camera.eye = {not_a_number, 0, 0};
        // Intrinsics cameras: zero and infinite focal lengths, a NaN
        // principal point, a singular pose (no inverse: a NaN position).
        setups[6].camera.intrinsics = Intrinsics{.fx = 0.0f, .fy = 0.0f, .cx = 8.0f, .cy = 8.0f};
        setups[7].camera.intrinsics = Intrinsics{.fx = inf, .fy = 1.0f, .cx = 8.0f, .cy = 8.0f, .skew = -inf};
        setups[8].camera.intrinsics = Intrinsics{.fx = 16.0f, .fy = 16.0f, .cx = not_a_number, .cy = 8.0f};
        setups[9].camera.intrinsics = Intrinsics{.fx = 16.0f, .fy = 16.0f, .cx = 8.0f, .cy = 8.0f};
        setups[9].camera.extrinsics = glm::mat4(0.0f);
        for (FrameSetup& setup : setups) {
            setup.options.shading = Shading::phong;
            setup.background = {not_a_number, -1, 2};
            Renderer renderer(16, 16);
            Material material;
            material.shininess = not_a_number;
            renderer.begin_frame(setup);
            renderer.draw(mesh, material, glm::mat4(1.0f));
            renderer.end_frame();
            check_depth_valid(renderer.framebuffer());
            for (const std::uint32_t p : pixels(renderer.framebuffer())) CHECK((p >> 24) == 0xffu);
        }
    }

    TEST_CASE("Renderer: out-of-range indices and broken meshes are a clear raster::Error, before any drawing") {
        Renderer renderer(8, 8);
        renderer.begin_frame(look_down_z());
        Mesh mesh = triangles({{-1, -1, -2}, {1, -1, -2}, {0, 1, -2}});
        mesh.indices = {0, 1, 2, 0, 2, 3};
        CHECK_THROWS_WITH_AS(renderer.draw(mesh, {}, glm::mat4(1.0f)), "Renderer::draw: index 5 is 3, expected < 3",
                             Error);
        mesh.indices = {0, 1, 2, 0, 0xffffffffu, 1};
        CHECK_THROWS_WITH_AS(renderer.draw(mesh, {}, glm::mat4(1.0f)),
                             "Renderer::draw: index 4 is 4294967295, expected < 3", Error);
        mesh.indices = {0, 1};
        CHECK_THROWS_WITH_AS(renderer.draw(mesh, {}, glm::mat4(1.0f)),
                             "Renderer::draw: index count 2 is not a multiple of 3", Error);
        mesh.indices = {0, 1, 2};
        mesh.normals = {{0, 0, 1}};
        CHECK_THROWS_WITH_AS(renderer.draw(mesh, {}, glm::mat4(1.0f)), "Renderer::draw: 1 normals for 3 positions",
                             Error);
        Mesh indices_only;
        indices_only.indices = {0, 0, 0};
        CHECK_THROWS_AS(renderer.draw(indices_only, {}, glm::mat4(1.0f)), Error);
        renderer.end_frame();
        CHECK(renderer.stats().triangles_in == 0);
        for (const std::uint32_t p : pixels(renderer.framebuffer())) CHECK(p == background);
    }

    TEST_CASE("Renderer: meshes of 0 triangles draw nothing") {
        Mesh no_indices = triangles({{-1, -1, -2}, {1, -1, -2}, {0, 1, -2}});
        no_indices.indices.clear();
        for (const Mesh& mesh : {Mesh{}, no_indices}) {
            const Renderer r = render(16, 16, mesh);
            CHECK(r.stats().triangles_in == 0);
            CHECK(r.stats().pixels_shaded == 0);
            for (const std::uint32_t p : pixels(r.framebuffer())) CHECK(p == background);
        }
    }

    TEST_CASE("Renderer: a 1x1 image covers its one pixel center or not") {
        const Renderer covered = render(1, 1, triangles({{-1, -1, -2}, {1, -1, -2}, {0, 1, -2}}));
        CHECK(covered.framebuffer().pixel(0, 0) == white);
        CHECK(covered.stats().pixels_shaded == 1);
        // A triangle in the lower-left quarter misses the center (0.5, 0.5).
        const Renderer missed = render(1, 1, triangles({{-2, -2, -2}, {-0.2f, -2, -2}, {-2, -0.2f, -2}}));
        CHECK(missed.framebuffer().pixel(0, 0) == background);
        CHECK(missed.stats().pixels_shaded == 0);
    }

    TEST_CASE("Renderer: image sizes outside 1 to 16384 are refused before allocating") {
        for (const auto& size : {std::pair{0, 1}, {1, 0}, {-1, 5}, {16385, 1}, {1, 16385}, {INT32_MAX, INT32_MAX}}) {
            const int w = size.first, h = size.second;
            CAPTURE(w);
            CAPTURE(h);
            CHECK_THROWS_AS(Renderer(w, h), Error);
        }
        CHECK_THROWS_WITH(Renderer(16385, 2), "Renderer: image size 16385x2 is outside 1x1 to 16384x16384");
    }

    TEST_CASE("Renderer: a draw past max_draw_vertices is refused before any work") {
        Renderer renderer(8, 8);
        renderer.begin_frame(look_down_z());
        Mesh mesh;
        mesh.positions.resize(max_draw_vertices + 1);  // 805 MB of zeros
        mesh.indices = {0, 1, 2};
        CHECK_THROWS_WITH_AS(renderer.draw(mesh, {}, glm::mat4(1.0f)),
                             ("Renderer::draw: " + std::to_string(max_draw_vertices + 1) +
                              " positions, expected at most " + std::to_string(max_draw_vertices))
                                 .c_str(),
                             Error);
        renderer.end_frame();
    }

    TEST_CASE("Renderer: memory_needed is what a renderer allocates once its triangle batch has been used") {
#ifdef RASTER_SANITIZER_ALLOCATOR
        MESSAGE("skipped: the sanitizer's allocator does not report through mallinfo2");
#else
        // glibc counts heap bytes in use (uordblks) and mmapped blocks (hblkhd,
        // where buffers this large go); the renderer's own small members and the
        // page rounding of each block are well within 1%.
        const auto in_use = [] {
            const struct mallinfo2 info = ::mallinfo2();
            return std::uint64_t(info.uordblks + info.hblkhd);
        };
        const std::uint64_t before = in_use();
        Renderer renderer(1000, 700, {.threads = 1});
        const std::uint64_t needed = Renderer::memory_needed(1000, 700, 1);
        const std::uint64_t constructed = in_use() - before;
        CAPTURE(constructed);
        CAPTURE(needed);
        // The chunks' set-up triangles are allocated with the renderer, in
        // huge pages the first frame touches (platform.hpp); only the tile
        // lists grow with use.
        CHECK(double(constructed) <= 1.01 * double(needed));
        CHECK(double(constructed) >= 0.9 * double(needed));

        // A batch is 32 chunks of 1024 triangles at one thread (pipeline/batch.cpp): a
        // frame of that many small triangles, each in one tile, uses every chunk.
        constexpr std::size_t batch = 32 * 1024;
        Mesh mesh = triangles({{-0.01f, -0.01f, -2}, {0.01f, -0.01f, -2}, {0, 0.01f, -2}});
        mesh.indices.resize(3 * batch);
        for (std::size_t i = 0; i < mesh.indices.size(); ++i) mesh.indices[i] = std::uint32_t(i % 3);
        const std::uint64_t mesh_bytes = in_use() - before - constructed;
        renderer.begin_frame(look_down_z());
        renderer.draw(mesh, {}, glm::mat4(1.0f));
        renderer.end_frame();
        REQUIRE(renderer.stats().triangles_drawn == batch);
        // On top of memory_needed, the tile lists grow with use: an entry and a
        // tile rectangle, 12 bytes, per triangle in one tile (bin.hpp).
        const std::uint64_t allocated = in_use() - before - mesh_bytes;
        CAPTURE(allocated);
        CHECK(double(allocated) >= 0.99 * double(needed));
        CHECK(double(allocated) <= 1.01 * double(needed + 12 * batch));
#endif
    }

    TEST_CASE("Renderer: a 16384x16384 image takes the 2 GiB it announces and draws a small triangle exactly") {
        // 8 bytes per pixel for the framebuffer: 2 GiB at the largest size (and
        // 2 MiB to align it to huge pages), plus the batch (6.5 MiB of set-up
        // triangles at one thread, in 8 MiB of huge pages and 2 MiB of their
        // alignment), each of its 32 chunks' tile offsets (65536 tiles, 520
        // KiB a chunk) and a 32 KiB tile per thread; at 2 threads the batch
        // has 64 chunks (12.6 MiB of set-up triangles in 14 and 2).
        const std::uint64_t needed = Renderer::memory_needed(16384, 16384);
        CHECK(needed >= (std::uint64_t(2) << 30));
        CHECK(Renderer::memory_needed(16384, 16384, 1) < (std::uint64_t(2) << 30) + (std::uint64_t(30) << 20));
        CHECK(Renderer::memory_needed(16384, 16384, 2) < (std::uint64_t(2) << 30) + (std::uint64_t(52) << 20));
        // A triangle of about 16 pixels at the image's center; everything else
        // stays background.
        const float d = 2.0f, half = 8.0f / 16384.0f * d;
        const Renderer r = render(16384, 16384, triangles({{-half, -half, -d}, {half, -half, -d}, {0, half, -d}}));
        CHECK(r.stats().triangles_drawn == 1);
        const std::uint64_t shaded = r.stats().pixels_shaded;
        CHECK(shaded >= 8);
        CHECK(shaded <= 40);
        CHECK(r.framebuffer().pixel(8192, 8192) == white);
        CHECK(count_white(r.framebuffer()) == shaded);
        CHECK(r.framebuffer().pixel(0, 0) == background);
        CHECK(r.framebuffer().pixel(16383, 16383) == background);
    }

}  // TEST_SUITE
