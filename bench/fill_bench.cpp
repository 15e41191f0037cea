// The depth-only path against the flat-shaded fill path, end to end, one
// thread, per ISA (docs/shadows.md, "The depth-only path against flat
// fill"): the same mesh of A-pixel triangles drawn
// - fill/flat/area:A: through Renderer::draw, flat shading, one sample,
//   one directional light, no culling: a frame of transform, setup,
//   binning, rasterization, the constant color's store and the
//   framebuffer's clear and store;
// - fill/depth/area:A: as the caster of a directional light's shadow map
//   (FrameSetup::shadow_casters, no draw), whose texels are as large as
//   the flat frame's pixels: begin_frame's map pass, the same front end
//   into the light's clip space, the depth-only kernel and the map's tile
//   clear, copy and summary (a 1x1 framebuffer, so the frame around it
//   costs next to nothing).
// Right triangles with legs sqrt(2 A) px, rotated and placed at random over
// a 1024 x 1024 square, 4 layers of coverage; each triangle nearer than the
// ones before it, to the camera and to the light, so every pixel or texel
// it covers passes the depth test in both. Counters: triangles and pixels
// (texels) written, per second of the thread's CPU time.
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>

#include <benchmark/benchmark.h>

#include "benchmarks.hpp"

namespace raster::bench {

namespace {

constexpr int side = 1024;  // pixels across the square the triangles cover
// The camera sees the square [-1, 1]^2 of the plane z = 0 from z = 100, so
// the triangles' depths, up to `depth_span` toward it, change their size
// on screen by under 0.5%; the near and far planes hug them, so that the
// window depths of successive triangles stay apart.
constexpr float distance = 100.0f, depth_span = 0.5f;

Mesh fill_mesh(int area) {
    const int count = 4 * side * side / area;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double leg = std::sqrt(2.0 * area) * 2.0 / side;  // world units
    Mesh mesh;
    for (int k = 0; k < count; ++k) {
        const double a = 6.283185307 * unit(rng);
        const double ux = std::cos(a) * leg, uy = std::sin(a) * leg;
        const double x0 = -1.0 + leg + (2.0 - 2.0 * leg) * unit(rng), y0 = -1.0 + leg + (2.0 - 2.0 * leg) * unit(rng);
        const float z = depth_span * float(k + 1) / float(count);
        const auto first = std::uint32_t(mesh.positions.size());
        mesh.positions.push_back({float(x0), float(y0), z});
        mesh.positions.push_back({float(x0 + ux), float(y0 + uy), z});
        mesh.positions.push_back({float(x0 - uy), float(y0 + ux), z});
        mesh.indices.insert(mesh.indices.end(), {first, first + 1, first + 2});
    }
    return mesh;
}

Camera fill_camera() {
    Camera camera;
    camera.eye = {0.0f, 0.0f, distance};
    camera.target = {0.0f, 0.0f, 0.0f};
    camera.fov_y_deg = float(2.0 * std::atan(1.0 / distance) * 180.0 / 3.14159265358979323846);
    camera.near_plane = distance - 1.0f;
    camera.far_plane = distance + 1.0f;
    return camera;
}

// Times frames of `renderer` with `setup`, each drawing `mesh` (none if
// null), after one untimed frame that grows and touches the renderer's
// buffers (without it the depth path's first frame, its vectors growing,
// was most of the time at 16 px); `counted` gives a frame's triangles and
// pixels (or texels) from its stats.
template <class Counted>
void time_frames(benchmark::State& state, Renderer& renderer, const FrameSetup& setup, const Mesh* mesh,
                 Counted counted) {
    const auto frame = [&] {
        renderer.begin_frame(setup);
        if (mesh) renderer.draw(*mesh, Material{}, glm::mat4(1.0f));
        renderer.end_frame();
    };
    frame();
    std::uint64_t triangles = 0, pixels = 0;
    for (auto _ : state) {
        frame();
        const auto [t, p] = counted(renderer.stats());
        triangles += t;
        pixels += p;
    }
    state.counters["triangles"] = benchmark::Counter(double(triangles), benchmark::Counter::kIsRate);
    state.counters["pixels"] = benchmark::Counter(double(pixels), benchmark::Counter::kIsRate);
}

void flat_fill_benchmark(benchmark::State& state, Isa isa, int area) {
    if (!isa_available(isa)) {
        state.SkipWithError("ISA not available");
        return;
    }
    const Mesh mesh = fill_mesh(area);
    const Light lights[] = {{.type = LightType::directional, .direction = {0, 0, -1}, .diffuse = {1, 1, 1}}};
    FrameSetup setup{.camera = fill_camera(), .lights = lights};
    setup.options = {.shading = Shading::flat, .cull = Cull::none};
    Renderer renderer(side, side, {.isa = isa, .threads = 1});
    time_frames(state, renderer, setup, &mesh,
                [](const FrameStats& stats) { return std::pair(stats.triangles_drawn, stats.pixels_shaded); });
}

void depth_fill_benchmark(benchmark::State& state, Isa isa, int area) {
    if (!isa_available(isa)) {
        state.SkipWithError("ISA not available");
        return;
    }
    const Mesh mesh = fill_mesh(area);
    // The map spans the scene bounds' circumscribed square, 2 r across
    // (docs/scene-format.md, "Shadows"): r * side texels make a texel as
    // large as a pixel of the flat frame.
    const float r = 0.5f * std::sqrt(8.0f + depth_span * depth_span);
    Light light{.type = LightType::directional, .direction = {0, 0, -1}, .diffuse = {1, 1, 1}};
    light.shadow = {.enabled = true, .resolution = int(std::lround(r * side)), .bias = 0.001f, .pcf = 1};
    const Light lights[] = {light};
    const ShadowCaster casters[] = {{mesh}};
    FrameSetup setup{.camera = fill_camera(), .lights = lights};
    setup.shadow_casters = casters;
    Renderer renderer(1, 1, {.isa = isa, .threads = 1});
    time_frames(state, renderer, setup, nullptr,
                [](const FrameStats& stats) { return std::pair(stats.shadow_triangles, stats.shadow_texels); });
}

}  // namespace

void register_fill_benchmarks() {
    for (const int area : {16, 64, 256, 1024, 4096})
        for (const Isa isa : isas) {
            const std::string suffix = "/area:" + std::to_string(area) + "/" + to_string(isa);
            benchmark::RegisterBenchmark(("fill/flat" + suffix).c_str(), flat_fill_benchmark, isa, area)
                ->Unit(benchmark::kMillisecond);
            benchmark::RegisterBenchmark(("fill/depth" + suffix).c_str(), depth_fill_benchmark, isa, area)
                ->Unit(benchmark::kMillisecond);
        }
}

}  // namespace raster::bench
