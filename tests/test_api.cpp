// The contract the public headers and docs/api.md state: errors are thrown as
// raster::Error and leave things unchanged, the framebuffer's initial state,
// the version constants, and the thread-safety rules (loaders reentrant,
// distinct renderers independent).
#include <doctest/doctest.h>
#include <glm/ext/matrix_transform.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <memory>
#include <new>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "raster/error.hpp"
#include "raster/framebuffer.hpp"
#include "raster/image_io.hpp"
#include "raster/mesh_io.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"
#include "raster/version.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path bunny_path = fs::path(RASTER_SOURCE_DIR) / "demos/models/bunny.obj";

raster::Mesh one_triangle(std::uint32_t last_index) {
    raster::Mesh mesh;
    mesh.positions = {{-0.5f, -0.5f, 0.0f}, {0.5f, -0.5f, 0.0f}, {0.0f, 0.5f, 0.0f}};
    mesh.indices = {0, 1, last_index};
    return mesh;
}

const raster::Light ambient[] = {{.type = raster::LightType::ambient, .ambient = {1.0f, 1.0f, 1.0f}}};

// What the error says, or "" if `call` did not throw raster::Error.
template <class Call>
std::string error_of(Call&& call) {
    try {
        call();
    } catch (const raster::Error& e) {
        return e.what();
    }
    return "";
}

// The bunny, loaded and drawn in one go: what one thread does.
raster::Framebuffer render_bunny() {
    const raster::Mesh bunny = raster::load_obj(bunny_path);
    raster::FrameSetup setup;
    setup.camera.eye = {0.0f, 5.0f, 25.0f};
    setup.camera.target = {0.0f, 5.0f, 0.0f};
    setup.lights = ambient;
    raster::Renderer renderer(96, 64);
    renderer.begin_frame(setup);
    renderer.draw(bunny, {}, glm::mat4(1.0f));
    renderer.end_frame();
    return renderer.framebuffer();
}

bool same_pixels(const raster::Framebuffer& a, const raster::Framebuffer& b) {
    const std::size_t n = std::size_t(a.width()) * std::size_t(a.height());
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.color(), b.color(), n * sizeof(std::uint32_t)) == 0 &&
           std::memcmp(a.depth(), b.depth(), n * sizeof(float)) == 0;
}

}  // namespace

TEST_SUITE("api") {
    TEST_CASE("sizes out of range are raster::Error naming the size") {
        CHECK(error_of([] { raster::Framebuffer(-1, 4); }) == "Framebuffer: width is -1, expected >= 0");
        CHECK(error_of([] { raster::Framebuffer(4, -2); }) == "Framebuffer: height is -2, expected >= 0");
        CHECK(raster::Framebuffer(0, 0).width() == 0);
        CHECK(error_of([] { raster::Renderer(0, 10); }) == "Renderer: image size 0x10 is outside 1x1 to 16384x16384");
        CHECK(error_of([] { raster::Renderer(16385, 1); }) != "");
        CHECK(error_of([] { raster::Renderer(16384, 1); }) == "");
    }

    TEST_CASE("a renderer before its first frame: color 0, depth 1") {
        raster::Renderer renderer(3, 2);
        const raster::Framebuffer& fb = renderer.framebuffer();
        REQUIRE(fb.width() == 3);
        REQUIRE(fb.height() == 2);
        for (int i = 0; i < 6; ++i) {
            CHECK(fb.color()[i] == 0u);
            CHECK(fb.depth()[i] == 1.0f);
        }
    }

    TEST_CASE("Framebuffer is a value: copies are independent, moves leave an empty one") {
        // 600 x 500: 2.4 MB, past the size that takes huge-page-aligned storage.
        for (const auto& size : {std::pair{3, 2}, std::pair{600, 500}}) {
            const int w = size.first, h = size.second;
            CAPTURE(w);
            raster::Framebuffer a(w, h);
            a.clear(0x11223344u, 0.25f);
            a.color()[w * h - 1] = 7u;
            raster::Framebuffer b = a;
            CHECK(same_pixels(a, b));
            b.color()[0] = 9u;
            CHECK(a.color()[0] == 0x11223344u);
            CHECK(a.depth()[w * h - 1] == 0.25f);
            raster::Framebuffer c = std::move(b);
            CHECK(b.width() == 0);
            CHECK(b.color() == nullptr);
            CHECK(c.pixel(0, 0) == 9u);
            CHECK(c.pixel(w - 1, h - 1) == 7u);
            c = a;
            CHECK(same_pixels(c, a));
            b = std::move(c);
            CHECK(same_pixels(b, a));
            CHECK(raster::Framebuffer::memory_needed(w, h) >= std::uint64_t(w) * h * 8);
        }
        // Sides whose byte count would wrap a size_t fail as an allocation.
        CHECK_THROWS_AS(raster::Framebuffer(INT32_MAX, INT32_MAX), std::bad_alloc);
    }

    TEST_CASE("a reused renderer's frames equal a fresh renderer's, whatever the frames before") {
        // The background fill skips tiles that already hold the background
        // (pipeline/batch.hpp): a frame must not see pixels of an earlier frame
        // whether it draws over them, leaves them, or changes the background.
        // 200 x 130: tiles of 64 leave partial tiles on the right and bottom.
        const raster::Mesh triangle = one_triangle(2);
        struct Frame {
            bool draw;
            glm::vec3 background;
        };
        const Frame frames[] = {{false, {0, 0, 0}},          {true, {0.2f, 0.3f, 0.4f}}, {false, {0.2f, 0.3f, 0.4f}},
                                {false, {0.2f, 0.3f, 0.4f}}, {true, {0.2f, 0.3f, 0.4f}}, {false, {1, 0, 0}},
                                {true, {1, 0, 0}},           {true, {0, 0, 0}}};
        const auto render = [&](raster::Renderer& renderer, const Frame& f) {
            raster::FrameSetup setup;
            setup.camera.eye = {0.0f, 0.0f, 1.5f};
            setup.lights = ambient;
            setup.background = f.background;
            renderer.begin_frame(setup);
            if (f.draw) renderer.draw(triangle, {}, glm::mat4(1.0f));
            renderer.end_frame();
        };
        raster::Renderer reused(200, 130);
        for (const Frame& f : frames) {
            render(reused, f);
            raster::Renderer fresh(200, 130);
            render(fresh, f);
            CAPTURE(f.draw);
            CHECK(same_pixels(reused.framebuffer(), fresh.framebuffer()));
        }
    }

    TEST_CASE("keep_depth = false leaves color as it is, across batches and frames") {
        // 640 x 480 x 8 bytes is over 2 MiB: the framebuffer is huge-page
        // aligned and tiles leave by streamed stores; 200 x 130 takes the
        // plain stores of an unaligned framebuffer.
        for (const auto& size : {std::pair{640, 480}, std::pair{200, 130}}) {
            const int width = size.first, height = size.second;
            // 32768 copies of a near triangle fill one batch at 2 threads
            // (32 chunks of 1024, pipeline/batch.cpp): the far triangle, alone in
            // the next batch, is hidden by them only if the first batch's
            // depth was kept.
            // Small, so that 32768 layers cost little to rasterize.
            raster::Mesh near = one_triangle(2);
            for (glm::vec3& p : near.positions) p *= 0.1f;
            near.indices.resize(3 * 32768);
            for (std::size_t i = 0; i < near.indices.size(); ++i) near.indices[i] = std::uint32_t(i % 3);
            raster::Mesh far = one_triangle(2);
            for (glm::vec3& p : far.positions) p = 2.0f * p - glm::vec3(0.0f, 0.0f, 1.0f);
            raster::Material red, blue;
            red.ambient = {1, 0, 0};
            blue.ambient = {0, 0, 1};
            const auto render = [&](raster::Renderer& renderer, bool draw, bool keep_depth) {
                raster::FrameSetup setup;
                setup.camera.eye = {0.0f, 0.0f, 1.5f};
                setup.lights = ambient;
                setup.background = {0.2f, 0.3f, 0.4f};
                setup.keep_depth = keep_depth;
                renderer.begin_frame(setup);
                if (draw) {
                    renderer.draw(near, red, glm::mat4(1.0f));
                    renderer.draw(far, blue, glm::mat4(1.0f));
                }
                renderer.end_frame();
            };
            const bool frames[][2] = {{true, false}, {true, false}, {false, false}, {true, true},
                                      {false, true}, {true, false}, {true, true}};
            raster::Renderer discarding(width, height, {.threads = 2});
            for (const auto& frame : frames) {
                const bool draw = frame[0], keep_depth = frame[1];
                render(discarding, draw, keep_depth);
                raster::Renderer fresh(width, height, {.threads = 2});
                render(fresh, draw, true);
                CAPTURE(width);
                CAPTURE(draw);
                CAPTURE(keep_depth);
                const std::size_t n = std::size_t(width) * std::size_t(height);
                CHECK(std::memcmp(discarding.framebuffer().color(), fresh.framebuffer().color(),
                                  n * sizeof(std::uint32_t)) == 0);
                if (keep_depth) CHECK(same_pixels(discarding.framebuffer(), fresh.framebuffer()));
            }
        }
    }

    TEST_CASE("draw and end_frame outside a frame throw") {
        raster::Renderer renderer(8, 8);
        CHECK(error_of([&] { renderer.draw(one_triangle(2), {}, glm::mat4(1.0f)); }) ==
              "Renderer::draw: called outside begin_frame() / end_frame()");
        CHECK(error_of([&] { renderer.end_frame(); }) == "Renderer::end_frame: called without begin_frame()");
    }

    TEST_CASE("a draw that throws draws nothing and leaves the frame open") {
        raster::Renderer renderer(16, 16);
        raster::FrameSetup setup;
        setup.camera.eye = {0.0f, 0.0f, 2.0f};
        setup.lights = ambient;
        setup.options.cull = raster::Cull::none;
        renderer.begin_frame(setup);
        CHECK(error_of([&] { renderer.draw(one_triangle(3), {}, glm::mat4(1.0f)); }) ==
              "Renderer::draw: index 2 is 3, expected < 3");
        CHECK(renderer.stats().triangles_in == 0);
        renderer.draw(one_triangle(2), {}, glm::mat4(1.0f));  // the frame is still usable
        renderer.end_frame();
        CHECK(renderer.stats().triangles_in == 1);
        CHECK(renderer.stats().pixels_shaded > 0);
    }

    TEST_CASE("write_png failures name the file and leave nothing behind") {
        const fs::path folder = fs::temp_directory_path() / "raster-test-api-no-such-dir";
        fs::remove_all(folder);
        const fs::path file = folder / "x.png";
        CHECK(error_of([&] { raster::write_png(raster::Framebuffer(2, 2), file); }) ==
              file.string() + ": cannot write PNG: No such file or directory");
        CHECK(error_of([] { raster::write_png(raster::Framebuffer(), "empty.png"); }) ==
              "empty.png: cannot write PNG: the framebuffer is empty");
        CHECK(!fs::exists("empty.png"));
    }

    TEST_CASE("a MeshView of a caller's own arrays draws what its Mesh draws: draws, shadows, draw_scene") {
        raster::Mesh sphere = raster::make_sphere(0.8f, 48, 96);  // a large draw
        for (const glm::vec3& n : sphere.normals) sphere.colors.emplace_back(0.5f + 0.5f * n, 1.0f);
        const raster::Mesh plane = raster::make_plane(4.0f, 2);  // a small, deferred one
        // The sphere's arrays as a caller keeps them (numpy's layout: rows of floats), read in place.
        struct Arrays {
            std::vector<float> positions, normals, colors;
            std::vector<std::uint32_t> indices;
            raster::MeshView view;
        };
        const auto floats = [](const auto& v) {
            const float* first = &v[0][0];
            return std::vector<float>(first, first + v.size() * v[0].length());
        };
        auto arrays = std::make_shared<Arrays>(
            Arrays{floats(sphere.positions), floats(sphere.normals), floats(sphere.colors), sphere.indices, {}});
        arrays->view = {
            .positions = {reinterpret_cast<const glm::vec3*>(arrays->positions.data()), sphere.positions.size()},
            .normals = {reinterpret_cast<const glm::vec3*>(arrays->normals.data()), sphere.normals.size()},
            .indices = arrays->indices,
            .uvs = {},
            .colors = {reinterpret_cast<const glm::vec4*>(arrays->colors.data()), sphere.colors.size()}};
        REQUIRE(static_cast<const void*>(arrays->view.positions.data()) != sphere.positions.data());

        raster::Light lights[] = {
            {.type = raster::LightType::ambient, .ambient = glm::vec3(0.2f)},
            raster::with_color({.type = raster::LightType::directional, .direction = {-0.3f, -1.0f, -0.2f}},
                               glm::vec3(0.8f))};
        lights[1].shadow = {.enabled = true, .resolution = 256, .bias = 0.01f, .pcf = 3};
        const glm::mat4 lifted = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 1.0f, 0.0f));
        raster::FrameSetup setup;
        setup.camera = {.eye = {0.0f, 2.5f, 4.0f}, .target = {0.0f, 0.5f, 0.0f}};
        setup.lights = lights;
        setup.options.shading = raster::Shading::gouraud;
        const auto render = [&](const raster::MeshView& ball, const raster::MeshView& floor) {
            const raster::ShadowCaster casters[] = {{ball, lifted}, {floor, glm::mat4(1.0f)}};
            setup.shadow_casters = casters;
            raster::Renderer renderer(96, 64, {.threads = 2});
            renderer.begin_frame(setup);
            renderer.draw_surface(ball, {}, lifted);
            renderer.draw(floor, {}, glm::mat4(1.0f));
            renderer.end_frame();
            CHECK(renderer.stats().shadow_triangles > 0);
            return renderer.framebuffer();
        };
        const raster::Framebuffer owned = render(sphere, plane);
        CHECK(same_pixels(render(arrays->view, plane), owned));

        // A ModelPart owning the caller's arrays (shared_ptr's aliasing
        // constructor) draws as share_mesh's copy does.
        raster::Scene scene;
        scene.camera = setup.camera;
        scene.lights.assign(std::begin(lights), std::end(lights));
        scene.render.shading = raster::Shading::gouraud;
        scene.objects.push_back({{{raster::share_mesh(sphere), {}, lifted}}, "", glm::mat4(1.0f)});
        scene.objects.push_back({{{raster::share_mesh(plane), {}, glm::mat4(1.0f)}}, "", glm::mat4(1.0f)});
        raster::Renderer scene_renderer(96, 64);
        raster::draw_scene(scene_renderer, scene);
        const raster::Framebuffer shared = scene_renderer.framebuffer();
        scene.objects[0].parts[0].mesh = std::shared_ptr<const raster::MeshView>(arrays, &arrays->view);
        raster::draw_scene(scene_renderer, scene);
        CHECK(same_pixels(scene_renderer.framebuffer(), shared));

        // The view reads the arrays where they are: moving the caller's
        // positions moves the ball in the next frame.
        for (std::size_t i = 1; i < arrays->positions.size(); i += 3) arrays->positions[i] += 0.3f;
        raster::draw_scene(scene_renderer, scene);
        CHECK_FALSE(same_pixels(scene_renderer.framebuffer(), shared));
    }

    TEST_CASE("the version constants agree with version_string") {
        CHECK(std::to_string(raster::version_major) + "." + std::to_string(raster::version_minor) + "." +
                  std::to_string(raster::version_patch) ==
              raster::version_string);
    }

    TEST_CASE("loaders and distinct renderers run concurrently with the serial result") {
        const raster::Framebuffer serial = render_bunny();
        std::vector<raster::Framebuffer> results(4);
        std::vector<std::thread> threads;
        for (raster::Framebuffer& result : results) threads.emplace_back([&result] { result = render_bunny(); });
        for (std::thread& thread : threads) thread.join();
        for (const raster::Framebuffer& result : results) CHECK(same_pixels(result, serial));
        // Something was drawn: the comparison is not between empty images.
        CHECK(serial.depth()[32 * 96 + 48] < 1.0f);
    }

    TEST_CASE("memory_needed refuses the sizes the constructors refuse (issue 23 bug 3)") {
        using raster::Renderer;
        CHECK(error_of([] { Renderer::memory_needed(-5, 10, 1); }) ==
              "Renderer::memory_needed: image size -5x10 is outside 1x1 to 16384x16384");
        CHECK(error_of([] { Renderer::memory_needed(10, 0, 1); }) ==
              "Renderer::memory_needed: image size 10x0 is outside 1x1 to 16384x16384");
        CHECK(error_of([] { Renderer::memory_needed(16385, 10, 1); }) ==
              "Renderer::memory_needed: image size 16385x10 is outside 1x1 to 16384x16384");
        CHECK(error_of([] {
                  Renderer::memory_needed(10, 10, -1);
              }).starts_with("Renderer: RendererConfig::threads is -1"));
        CHECK(Renderer::memory_needed(16384, 16384, 1) > (std::uint64_t(2) << 30));
        CHECK(error_of([] { raster::Framebuffer::memory_needed(-5, 10); }) ==
              "Framebuffer: width is -5, expected >= 0");
        CHECK(raster::Framebuffer::memory_needed(0, 0) == 0);
    }

    TEST_CASE(
        "the sample count: refused outside 1, 2, 4, 8, 16; memory_needed counts 12 bytes a sample, in huge pages") {
        using raster::Renderer;
        for (const int samples : {0, 3, 32, -1}) {
            CAPTURE(samples);
            CHECK(error_of([&] { Renderer(16, 16, {.threads = 1, .samples = samples}); }) ==
                  "Renderer: " + std::to_string(samples) + " samples per pixel, expected 1, 2, 4, 8 or 16");
            CHECK(error_of([&] { Renderer::memory_needed(16, 16, 1, samples); }) ==
                  "Renderer::memory_needed: " + std::to_string(samples) +
                      " samples per pixel, expected 1, 2, 4, 8 or 16");
        }
        // 1920x1080 is 30 x 17 tiles of 64 x 64 pixels, and each of the 2
        // threads has a scratch tile of its own (SampleBuffer). Each of the
        // three planes (depth and two color words) is in whole 2 MiB pages,
        // and one more to align them.
        const std::uint64_t one = Renderer::memory_needed(1920, 1080, 2);
        const std::uint64_t tiles = 30 * 17 + 2, tile_pixels = tiles * 64 * 64;
        constexpr std::uint64_t page = 2 << 20;
        for (const int samples : {2, 4, 8, 16}) {
            const std::uint64_t plane = tile_pixels * std::uint64_t(samples) * 4;
            CHECK(Renderer::memory_needed(1920, 1080, 2, samples) - one ==
                  3 * ((plane + page - 1) / page * page + page) + tiles * 16);  // per tile: live and composed masks
        }
        MESSAGE("1920x1080, 16 samples, 2 threads: ", Renderer::memory_needed(1920, 1080, 2, 16), " bytes");
        CHECK(Renderer(8, 8, {.threads = 1, .samples = 4}).samples() == 4);
        CHECK(Renderer(8, 8, {.threads = 1}).samples() == 1);
    }
}

TEST_CASE("sRGB: the background and a surface of the same linear color get the same bytes (one encoder)") {
    // The scalar ISA's fragment stage and the background fill both go through
    // srgb_encode8 (pipeline/color.hpp), the same table on every ISA.
    raster::Mesh mesh;
    mesh.positions = {{-3.0f, -3.0f, 0.0f}, {3.0f, -3.0f, 0.0f}, {0.0f, 3.0f, 0.0f}};
    mesh.indices = {0, 1, 2};
    for (const glm::vec3 c :
         {glm::vec3(0.0f, 0.002f, 0.0031308f), glm::vec3(0.2f, 0.5f, 0.73f), glm::vec3(0.99f, 1.0f, 2.0f)}) {
        CAPTURE(c.x);
        raster::FrameSetup setup;
        setup.options.shading = raster::Shading::flat;
        setup.options.srgb = true;
        setup.background = c;
        raster::Renderer renderer(16, 16, {.isa = raster::Isa::scalar, .threads = 1});
        renderer.begin_frame(setup);
        renderer.draw(mesh, {.ambient = glm::vec3(0.0f), .diffuse = glm::vec3(0.0f), .emission = c}, glm::mat4(1.0f));
        renderer.end_frame();
        const raster::Framebuffer& fb = renderer.framebuffer();
        CHECK(renderer.stats().pixels_shaded > 0);
        CHECK(fb.depth()[8 * 16 + 8] < 1.0f);  // the surface covers the center
        CHECK(fb.pixel(8, 8) == fb.pixel(0, 0));
    }
}
