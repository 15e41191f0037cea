// Threads: the pool itself, how the renderer picks its thread count, and the
// promise that the image does not depend on it: every test scene renders bit
// for bit the same color and depth (and the same counts) at 1, 2, 3, 8 and 17
// threads, more threads than this machine's cores included. The renderers
// take every other setting from the default RendererConfig, so the per-ISA
// test runs cover each ISA. The stress test reuses renderers of several sizes
// and thread counts over many frames of alternating scenes; CI runs this
// suite under ThreadSanitizer (the tsan preset).
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include "pipeline/thread_pool.hpp"
#include "raster/error.hpp"
#include "raster/mesh_io.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"
#include "thread_scenes.hpp"

using raster::Renderer;
using raster::RendererConfig;
using raster::pipeline::ThreadPool;
using raster::test::NamedScene;

namespace {

struct Snapshot {
    std::vector<std::uint32_t> color;
    std::vector<float> depth;
    raster::FrameStats stats;
};

Snapshot snapshot(const Renderer& renderer) {
    const raster::Framebuffer& fb = renderer.framebuffer();
    const std::size_t n = std::size_t(fb.width()) * fb.height();
    return {{fb.color(), fb.color() + n}, {fb.depth(), fb.depth() + n}, renderer.stats()};
}

RendererConfig with_threads(int threads) {
    RendererConfig config;  // every other field (the ISA) stays the default
    config.threads = threads;
    return config;
}

Snapshot render(const raster::Scene& scene, int width, int height, int threads, int samples = 1) {
    RendererConfig config = with_threads(threads);
    config.samples = samples;
    Renderer renderer(width, height, config);
    raster::draw_scene(renderer, scene);
    return snapshot(renderer);
}

// Bit-identical color and depth (memcmp: depth compares its bits, not values)
// and equal counts.
void check_identical(const Snapshot& actual, const Snapshot& expected) {
    REQUIRE(actual.color.size() == expected.color.size());
    CHECK(std::memcmp(actual.color.data(), expected.color.data(), actual.color.size() * sizeof(std::uint32_t)) == 0);
    CHECK(std::memcmp(actual.depth.data(), expected.depth.data(), actual.depth.size() * sizeof(float)) == 0);
    CHECK(actual.stats.triangles_in == expected.stats.triangles_in);
    CHECK(actual.stats.triangles_clipped == expected.stats.triangles_clipped);
    CHECK(actual.stats.triangles_culled == expected.stats.triangles_culled);
    CHECK(actual.stats.triangles_drawn == expected.stats.triangles_drawn);
    CHECK(actual.stats.pixels_shaded == expected.stats.pixels_shaded);
}

// Sets an environment variable for one scope, restoring the old value.
class ScopedEnv {
public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        if (value) setenv(name, value, 1);
        else unsetenv(name);
    }
    ~ScopedEnv() {
        if (old_) setenv(name_, old_->c_str(), 1);
        else unsetenv(name_);
    }
    ScopedEnv(const ScopedEnv&) = delete;
    ScopedEnv& operator=(const ScopedEnv&) = delete;

private:
    const char* name_;
    std::optional<std::string> old_;
};

// Threads of this process (Linux: one entry per thread in /proc/self/task).
long process_threads() {
    const auto tasks = std::filesystem::directory_iterator("/proc/self/task");
    return long(std::distance(std::filesystem::begin(tasks), std::filesystem::end(tasks)));
}

std::string error_of(int threads) {
    try {
        Renderer renderer(8, 8, with_threads(threads));
    } catch (const raster::Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_SUITE("threads") {
    TEST_CASE("parallel_for calls every index exactly once, on workers in range, for any pool size") {
        for (const int threads : {1, 2, 3, 8, 17}) {
            CAPTURE(threads);
            ThreadPool pool(threads);
            CHECK(pool.size() == threads);
            for (const std::size_t count : {std::size_t(0), std::size_t(1), std::size_t(5), std::size_t(1000)}) {
                CAPTURE(count);
                std::vector<std::atomic<int>> calls(count);
                std::atomic<bool> worker_in_range{true};
                pool.parallel_for(count, [&](std::size_t i, int worker) {
                    calls[i].fetch_add(1);
                    if (worker < 0 || worker >= threads) worker_in_range = false;
                });
                int wrong = 0;
                for (const auto& c : calls) wrong += c.load() != 1;
                CHECK(wrong == 0);
                CHECK(worker_in_range.load());
            }
        }
    }

    TEST_CASE("parallel_for never runs two items on one worker at once") {
        ThreadPool pool(4);
        std::vector<std::atomic<int>> inside(4);
        std::atomic<bool> overlap{false};
        pool.parallel_for(2000, [&](std::size_t, int worker) {
            if (inside[std::size_t(worker)].fetch_add(1) != 0) overlap = true;
            inside[std::size_t(worker)].fetch_sub(1);
        });
        CHECK_FALSE(overlap.load());
    }

    TEST_CASE("parallel_for rethrows the first exception and the pool stays usable") {
        for (const int threads : {1, 3}) {
            ThreadPool pool(threads);
            CHECK_THROWS_WITH_AS(pool.parallel_for(100,
                                                   [](std::size_t i, int) {
                                                       if (i == 42) throw std::runtime_error("item 42");
                                                   }),
                                 "item 42", std::runtime_error);
            std::atomic<std::size_t> sum{0};
            pool.parallel_for(100, [&](std::size_t i, int) { sum += i; });
            CHECK(sum.load() == 4950);
        }
    }

    TEST_CASE("start runs a job while the caller goes on; wait, parallel_for or start join it first") {
        for (const int threads : {1, 2, 3}) {
            CAPTURE(threads);
            ThreadPool pool(threads);
            std::vector<std::atomic<int>> calls(1000);
            const auto count = [&](std::size_t i, int) { calls[i].fetch_add(1); };
            pool.start(calls.size(), count);
            // The next job runs only after every item of the started one.
            std::atomic<int> unfinished{0};
            pool.parallel_for(4, [&](std::size_t, int) {
                for (const auto& c : calls) unfinished += c.load() != 1;
            });
            CHECK(unfinished.load() == 0);
            pool.start(calls.size(), count);
            pool.wait();
            int wrong = 0;
            for (const auto& c : calls) wrong += c.load() != 2;
            CHECK(wrong == 0);
            pool.wait();  // nothing started: returns at once
            const auto fail = [](std::size_t i, int) {
                if (i == 7) throw std::runtime_error("item 7");
            };
            // With no other worker the job runs, and throws, in start().
            if (threads == 1) {
                CHECK_THROWS_WITH_AS(pool.start(10, fail), "item 7", std::runtime_error);
            } else {
                pool.start(10, fail);
                CHECK_THROWS_WITH_AS(pool.wait(), "item 7", std::runtime_error);
            }
            std::atomic<std::size_t> sum{0};
            pool.parallel_for(100, [&](std::size_t i, int) { sum += i; });
            CHECK(sum.load() == 4950);
        }
    }

    TEST_CASE("a renderer of N threads starts N - 1 worker threads (none for 1) and joins them") {
        // ThreadSanitizer starts a helper thread at the first thread
        // creation: get that over with before counting.
        { const ThreadPool warm(2); }
        const long before = process_threads();
        {
            const Renderer one(8, 8, with_threads(1));
            CHECK(process_threads() == before);
            const Renderer four(8, 8, with_threads(4));
            CHECK(process_threads() == before + 3);
        }
        // join() returns once a worker has finished; the kernel may list it
        // in /proc for a moment longer (seen under ThreadSanitizer), so the
        // count is given up to two seconds to come back.
        long after = process_threads();
        for (int wait = 0; wait < 200 && after != before; ++wait) {
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
            after = process_threads();
        }
        CHECK(after == before);
    }

    TEST_CASE("the thread count: RendererConfig, else RASTER_THREADS, else the hardware's") {
        {
            const ScopedEnv env("RASTER_THREADS", "5");
            CHECK(Renderer(8, 8, with_threads(3)).threads() == 3);
            CHECK(Renderer(8, 8, with_threads(1)).threads() == 1);
            CHECK(Renderer(8, 8).threads() == 5);
        }
        {
            const ScopedEnv env("RASTER_THREADS", nullptr);
            CHECK(Renderer(8, 8).threads() >= 1);
        }
        CHECK(error_of(-1) ==
              "Renderer: RendererConfig::threads is -1, expected 0 to 256 (0: RASTER_THREADS or the hardware's "
              "thread count)");
        CHECK(error_of(257).find("RendererConfig::threads is 257") != std::string::npos);
        for (const char* bad : {"0", "x", "4x", "-2", "300"}) {
            CAPTURE(bad);
            const ScopedEnv env("RASTER_THREADS", bad);
            CHECK(error_of(0) ==
                  std::string("RASTER_THREADS: expected a whole number from 1 to 256, got '") + bad + "'");
        }
    }

    TEST_CASE("stats() counts the open frame across threads and begin_frame() resets it") {
        const raster::Mesh sphere = raster::make_sphere(1.0f, 40, 60);
        const raster::Light light{.type = raster::LightType::ambient, .ambient = {1, 1, 1}};
        raster::FrameSetup setup;
        setup.lights = {&light, 1};
        Renderer renderer(64, 64, with_threads(3));
        renderer.begin_frame(setup);
        renderer.draw(sphere, {}, glm::mat4(1.0f));
        CHECK(renderer.stats().triangles_in == sphere.triangle_count());
        renderer.draw(sphere, {}, glm::mat4(1.0f));
        renderer.end_frame();
        CHECK(renderer.stats().triangles_in == 2 * sphere.triangle_count());
        CHECK(renderer.stats().pixels_shaded > 0);
        renderer.begin_frame(setup);
        CHECK(renderer.stats().triangles_in == 0);
        CHECK(renderer.stats().pixels_shaded == 0);
    }

    TEST_CASE("small draws, whose assembly is deferred and batched, draw what the same draws at once draw") {
        // 160 small spheres in a 16 x 10 grid, each drawn twice, red then
        // blue (the same triangles: the first one drawn must win the depth
        // ties), 143 vertices and up to 240 triangles a draw, and a large
        // plane (12800 triangles, never deferred) after the first 50: the
        // pending draws overflow a batch (32768 triangles at these thread
        // counts) and the pending-vertex bound, and the plane runs them
        // early. The reference draws the same meshes padded with 4096 unused
        // vertices, which takes every draw past the deferral bound. Every
        // third sphere has vertex colors and is a surface draw. The deferred
        // renderer draws from a copy that is overwritten as soon as draw()
        // returns (a mesh may be released then), so what it defers must be
        // its own copy.
        raster::Mesh plane = raster::make_plane(2.0f, 80);
        for (glm::vec3& p : plane.positions) p = glm::vec3(p.x, p.z, -0.3f);
        std::vector<raster::Mesh> meshes;
        for (int k = 0; k < 160; ++k) {
            raster::Mesh m = raster::make_sphere(0.05f, 10, 12);
            for (glm::vec3& p : m.positions)
                p += glm::vec3(-0.9f + 0.12f * float(k % 16), -0.9f + 0.18f * float(k / 16), 0.0f);
            if (k % 3 == 0)
                for (const glm::vec3& p : m.positions) m.colors.push_back({p.x + 1.0f, p.y + 1.0f, 0.5f, 1.0f});
            meshes.push_back(m);
            meshes.push_back(std::move(m));
            if (k == 49) meshes.push_back(plane);
        }
        const auto padded = [](raster::Mesh m) {
            m.positions.resize(m.positions.size() + 4096, glm::vec3(0.0f));
            m.normals.resize(m.positions.size(), glm::vec3(0.0f, 0.0f, 1.0f));
            m.uvs.resize(m.positions.size());  // primitives carry texture coordinates
            if (!m.colors.empty()) m.colors.resize(m.positions.size(), glm::vec4(1.0f));
            return m;
        };
        const auto draw = [](Renderer& renderer, const raster::Mesh& mesh, const raster::Material& material) {
            if (mesh.colors.empty()) return renderer.draw(mesh, material, glm::mat4(1.0f));
            renderer.draw_surface(mesh, raster::SurfaceMaterial{.shading = material}, glm::mat4(1.0f));
        };
        raster::Material red, blue;
        red.diffuse = {0.9f, 0.1f, 0.1f};
        blue.diffuse = {0.1f, 0.1f, 0.9f};
        const raster::Light lights[] = {{.type = raster::LightType::ambient, .ambient = {0.2f, 0.2f, 0.2f}},
                                        {.type = raster::LightType::point,
                                         .position = {0.5f, 0.5f, 1.0f},
                                         .diffuse = {0.8f, 0.7f, 0.6f},
                                         .specular = {1, 1, 1}}};
        for (const raster::Shading shading :
             {raster::Shading::flat, raster::Shading::gouraud, raster::Shading::phong}) {
            CAPTURE(int(shading));
            raster::FrameSetup setup;
            setup.camera.eye = {0.0f, 0.0f, 2.5f};
            setup.lights = lights;
            setup.options.shading = shading;
            setup.options.cull = raster::Cull::none;
            for (const int threads : {1, 2, 3}) {
                CAPTURE(threads);
                Renderer deferred(160, 120, with_threads(threads)), at_once(160, 120, with_threads(threads));
                deferred.begin_frame(setup);
                at_once.begin_frame(setup);
                for (std::size_t i = 0; i < meshes.size(); ++i) {
                    const raster::Material& material = i % 2 == 0 ? red : blue;
                    raster::Mesh input = meshes[i];
                    draw(deferred, input, material);
                    std::fill(input.positions.begin(), input.positions.end(), glm::vec3(1e30f, -1e30f, 7.0f));
                    std::fill(input.normals.begin(), input.normals.end(), glm::vec3(0.0f, 1.0f, 0.0f));
                    std::fill(input.uvs.begin(), input.uvs.end(), glm::vec2(9.0f));
                    std::fill(input.colors.begin(), input.colors.end(), glm::vec4(0.0f, 1.0f, 0.0f, 0.5f));
                    std::fill(input.indices.begin(), input.indices.end(), 0u);
                    draw(at_once, padded(meshes[i]), material);
                }
                deferred.end_frame();
                at_once.end_frame();
                REQUIRE(deferred.stats().triangles_in > 32768);
                check_identical(snapshot(deferred), snapshot(at_once));
            }
        }
    }

    TEST_CASE("every test scene is bit-identical at 1, 2, 3, 8 and 17 threads") {
        for (const NamedScene& s : raster::test::thread_test_scenes()) {
            CAPTURE(s.name);
            const Snapshot reference = render(s.scene, s.scene.image.width, s.scene.image.height, 1);
            CHECK(reference.stats.pixels_shaded > 0);
            for (const int threads : {2, 3, 8, 17}) {
                CAPTURE(threads);
                check_identical(render(s.scene, s.scene.image.width, s.scene.image.height, threads), reference);
            }
        }
    }

    TEST_CASE("multisampled, every test scene is bit-identical at 1, 2, 3 and 8 threads (4 and 16 samples)") {
        for (const int samples : {4, 16}) {
            CAPTURE(samples);
            for (NamedScene s : raster::test::thread_test_scenes()) {
                CAPTURE(s.name);
                s.scene.image.background_alpha = 0.5f;  // the resolve's alpha too
                const Snapshot reference = render(s.scene, s.scene.image.width, s.scene.image.height, 1, samples);
                CHECK(reference.stats.pixels_shaded > 0);
                for (const int threads : {2, 3, 8}) {
                    CAPTURE(threads);
                    check_identical(render(s.scene, s.scene.image.width, s.scene.image.height, threads, samples),
                                    reference);
                }
            }
        }
    }

    TEST_CASE("the many-batch scene does what it is built for: several batches, clipping, first drawn wins") {
        const raster::Scene scene = raster::test::many_batches_scene(raster::Shading::flat);
        const int w = scene.image.width, h = scene.image.height;
        const Snapshot s = render(scene, w, h, 2);
        // More input triangles than the largest batch (68 chunks of 1024 at 17 threads).
        CHECK(s.stats.triangles_in > 68 * 1024);
        CHECK(s.stats.triangles_clipped > 0);
        // Objects 2 (red) and 3 (green) are the same plane: the second one,
        // at equal depth, fails LESS everywhere and changes nothing, while the
        // first one shows.
        raster::Scene without_second = scene, without_first = scene;
        without_second.objects.erase(without_second.objects.begin() + 3);
        without_first.objects.erase(without_first.objects.begin() + 2);
        CHECK(render(without_second, w, h, 2).color == s.color);
        CHECK(render(without_first, w, h, 2).color != s.color);
    }

    TEST_CASE("stress: renderers of several sizes and thread counts, many frames of alternating scenes") {
        struct Target {
            int width, height, threads;
        };
        const Target targets[] = {{1, 1, 2}, {97, 61, 3}, {256, 144, 4}, {130, 257, 8}};
        const std::vector<NamedScene> scenes = raster::test::thread_test_scenes();
        // References from fresh single-threaded renderers.
        std::vector<std::vector<Snapshot>> references;
        for (const Target& t : targets) {
            auto& row = references.emplace_back();
            for (const NamedScene& s : scenes) row.push_back(render(s.scene, t.width, t.height, 1));
        }
        std::vector<Renderer> renderers;
        for (const Target& t : targets) renderers.emplace_back(t.width, t.height, with_threads(t.threads));
        int frames = 0;
        for (int round = 0; round < 2; ++round) {
            for (std::size_t s = 0; s < scenes.size(); ++s) {
                for (std::size_t t = 0; t < renderers.size(); ++t) {
                    // Shift the scene per target so consecutive frames differ.
                    const std::size_t scene = (s + t + round) % scenes.size();
                    CAPTURE(scenes[scene].name);
                    CAPTURE(targets[t].width);
                    raster::draw_scene(renderers[t], scenes[scene].scene);
                    check_identical(snapshot(renderers[t]), references[t][scene]);
                    ++frames;
                }
            }
        }
        CHECK(frames >= 80);
    }
}
