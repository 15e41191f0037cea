// The back end alone (Backend::rasterize_tile on set-up triangles), one
// thread, per ISA:
// - shade/MODE/lights:L: a 128x128 quad (two large triangles, perspective
//   w from 1 to 2), so the time is fragment work: Mpix/s per core for flat,
//   Gouraud, Phong and Blinn-Phong with L point lights (flat and Gouraud
//   are lit per vertex, so their fragment cost does not depend on L);
// - shade_case/phong/lights:4/CASE: per-pixel Phong with 4 lights, one
//   factor changed at a time (light type, a non-integer shininess, sRGB
//   output, two-sided lighting): what each costs over point lights;
// - rasterize/area:A: batches of A-pixel triangles (random position and
//   orientation, flat shading) in a 256x256 target, 256K covered pixels per
//   batch: Mtris/s and Gpix/s;
// - rasterize_depth/area:A: the same triangles through the shadow maps'
//   depth-only kernel into a 256x256 map.
// Every triangle gets a depth below everything drawn before it, so each
// covered pixel passes the depth test and is shaded and written, with no
// clear inside the timed loop.
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include "benchmarks.hpp"
#include "pipeline/lighting.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline/render_target.hpp"
#include "pipeline/setup.hpp"
#include "pipeline_test_util.hpp"

namespace raster::bench {

namespace {

using namespace pipeline;

// Hands out decreasing depths: the floats below 1, one per call, ~10^9 of
// them; `clear` resets the depth to 1 when they run out so LESS keeps passing.
class FallingDepth {
public:
    explicit FallingDepth(RenderTarget& target) : clear_([&target] { target.clear(0u, 1.0f); }) {}
    explicit FallingDepth(std::function<void()> clear) : clear_(std::move(clear)) {}
    float next() {
        if (step_ == limit) {
            clear_();
            step_ = 0;
        }
        return std::bit_cast<float>(std::bit_cast<std::uint32_t>(1.0f) - 1 - step_++);
    }

private:
    static constexpr std::uint32_t limit = 1u << 29;
    std::function<void()> clear_;
    std::uint32_t step_ = 0;
};

struct DrawSet {
    std::vector<ShadeLight> storage;
    DrawRecord draw;
};

// The lighting of a shading benchmark: `count` lights of one type around the
// quad, in front of it (the spots aimed at its center with cones that hold
// it), with the material's shininess and the frame's sRGB and two-sided
// switches.
struct LightingCase {
    LightType type = LightType::point;
    int count = 1;
    float shininess = 32.0f;
    bool srgb = false;
    bool two_sided = false;
};

DrawSet make_draw(Shading shading, Reflection reflection, const LightingCase& lighting) {
    std::vector<Light> lights;
    for (int i = 0; i < lighting.count; ++i) {
        const float a = 6.2831853f * float(i) / float(lighting.count);
        const glm::vec3 position(2.0f * std::cos(a), 2.0f * std::sin(a), 3.0f);
        lights.push_back({.type = lighting.type,
                          .position = position,
                          .direction = glm::normalize(glm::vec3(0.0f, 0.0f, -0.5f) - position),
                          .diffuse = {0.6f, 0.6f, 0.6f},
                          .specular = {0.8f, 0.8f, 0.8f},
                          .attenuation = {1.0f, 0.05f, 0.01f},
                          .cutoff_deg = 60.0f,
                          .exponent = 4.0f});
    }
    const Material material{
        .diffuse = {0.8f, 0.5f, 0.3f}, .specular = {0.5f, 0.5f, 0.5f}, .shininess = lighting.shininess};
    const RenderOptions options{
        .shading = shading, .reflection = reflection, .two_sided = lighting.two_sided, .cull = Cull::none};
    DrawSet set;
    set.storage.reserve(lights.size());
    set.draw = {make_shade_params(material, lights, glm::vec3(0, 0, 4), options, set.storage), shading, lighting.srgb};
    return set;
}

ClipVertex quad_corner(double x, double y, double w, int size, const glm::vec3& world, const glm::vec3& normal) {
    ClipVertex v = test::window_vertex(x, y, 0.5, size, size, w);
    v.world = world;
    v.normal = glm::normalize(normal);
    v.color = glm::vec3(0.3f, 0.6f, 0.9f);
    return v;
}

void shade_benchmark(benchmark::State& state, Isa isa, Shading shading, Reflection reflection,
                     const LightingCase& lighting) {
    if (!isa_available(isa)) {
        state.SkipWithError("ISA not available");
        return;
    }
    constexpr int size = 128;
    const DrawSet set = make_draw(shading, reflection, lighting);
    const ClipVertex corners[4] = {
        quad_corner(0, 0, 1.0, size, {-1, 1, 0}, {-0.3f, 0.3f, 1}),
        quad_corner(size, 0, 1.5, size, {1, 1, -0.5f}, {0.3f, 0.3f, 1}),
        quad_corner(size, size, 2.0, size, {1, -1, -1}, {0.3f, -0.3f, 1}),
        quad_corner(0, size, 1.2, size, {-1, -1, -0.2f}, {-0.3f, -0.3f, 1}),
    };
    SetupTriangle triangles[2];
    const glm::vec3 flat_color(0.4f, 0.5f, 0.6f);
    if (!setup_triangle(corners[0], corners[2], corners[1], {size, size}, Cull::none, shading, flat_color, 0,
                        triangles[0]) ||
        !setup_triangle(corners[0], corners[3], corners[2], {size, size}, Cull::none, shading, flat_color, 0,
                        triangles[1])) {
        state.SkipWithError("quad setup failed");
        return;
    }
    RenderTarget target;
    target.resize(size, size);
    target.clear(0u, 1.0f);
    FallingDepth depth(target);
    const std::uint32_t order[2] = {0, 1};
    const TileWork work{0, 0, size, size, size, size, order, triangles, &set.draw, set.storage, &target};
    const Backend& backend = backend_for(isa);
    std::uint64_t pixels = 0;
    for (auto _ : state) {
        const float z = depth.next();
        triangles[0].depth = triangles[1].depth = {z, 0.0f, 0.0f};
        pixels += backend.rasterize_tile(work);
    }
    state.counters["pixels"] = benchmark::Counter(double(pixels), benchmark::Counter::kIsRate);
}

// Right triangles of `area` pixels with legs sqrt(2 area), rotated at
// random, inside a size x size target: 4 size^2 / area of them.
std::vector<SetupTriangle> random_triangles(int area, int size) {
    const int count = 4 * size * size / area;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double leg = std::sqrt(2.0 * area);
    std::vector<SetupTriangle> triangles;
    while (int(triangles.size()) < count) {
        const double a = 6.283185307 * unit(rng);
        const double ux = std::cos(a) * leg, uy = std::sin(a) * leg;
        const double x0 = leg + (size - 2 * leg) * unit(rng), y0 = leg + (size - 2 * leg) * unit(rng);
        auto snap = [](double v) { return std::round(v * 256.0) / 256.0; };
        const ClipVertex p0 = test::window_vertex(snap(x0), snap(y0), 0.5, size, size);
        const ClipVertex p1 = test::window_vertex(snap(x0 + ux), snap(y0 + uy), 0.5, size, size);
        const ClipVertex p2 = test::window_vertex(snap(x0 - uy), snap(y0 + ux), 0.5, size, size);
        SetupTriangle t;
        if (setup_triangle(p0, p1, p2, {size, size}, Cull::none, Shading::flat, glm::vec3(0.5f), 0, t))
            triangles.push_back(t);
    }
    return triangles;
}

void rasterize_benchmark(benchmark::State& state, Isa isa, int area) {
    if (!isa_available(isa)) {
        state.SkipWithError("ISA not available");
        return;
    }
    constexpr int size = 256;
    const DrawSet set = make_draw(Shading::flat, Reflection::phong, {});
    std::vector<SetupTriangle> triangles = random_triangles(area, size);
    std::vector<std::uint32_t> order(triangles.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = std::uint32_t(i);
    RenderTarget target;
    target.resize(size, size);
    target.clear(0u, 1.0f);
    FallingDepth depth(target);
    const TileWork work{0, 0, size, size, size, size, order, triangles.data(), &set.draw, set.storage, &target};
    const Backend& backend = backend_for(isa);
    std::uint64_t pixels = 0;
    for (auto _ : state) {
        for (SetupTriangle& t : triangles) t.depth = {depth.next(), 0.0f, 0.0f};
        pixels += backend.rasterize_tile(work);
    }
    const double tris = double(state.iterations()) * double(triangles.size());
    state.counters["triangles"] = benchmark::Counter(tris, benchmark::Counter::kIsRate);
    state.counters["pixels"] = benchmark::Counter(double(pixels), benchmark::Counter::kIsRate);
}

// The same triangles through the shadow maps' depth-only kernel
// (Backend::rasterize_depth, directional: the depth plane) into a 256^2 map.
void rasterize_depth_benchmark(benchmark::State& state, Isa isa, int area) {
    if (!isa_available(isa)) {
        state.SkipWithError("ISA not available");
        return;
    }
    constexpr int size = 256;
    std::vector<SetupTriangle> triangles = random_triangles(area, size);
    std::vector<std::uint32_t> order(triangles.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = std::uint32_t(i);
    std::vector<float> map(std::size_t(size) * size, 1.0f);
    FallingDepth depth([&map] { std::fill(map.begin(), map.end(), 1.0f); });
    const DepthTileWork work{0,          0,     size, size, size, size / block_size, order, triangles.data(),
                             map.data(), false, 0.0f, 1.0f};
    const Backend& backend = backend_for(isa);
    std::uint64_t texels = 0;
    for (auto _ : state) {
        for (SetupTriangle& t : triangles) t.depth = {depth.next(), 0.0f, 0.0f};
        texels += backend.rasterize_depth(work);
    }
    const double tris = double(state.iterations()) * double(triangles.size());
    state.counters["triangles"] = benchmark::Counter(tris, benchmark::Counter::kIsRate);
    state.counters["pixels"] = benchmark::Counter(double(texels), benchmark::Counter::kIsRate);
}

}  // namespace

void register_backend_benchmarks() {
    const struct {
        const char* name;
        Shading shading;
        Reflection reflection;
    } modes[] = {{"flat", Shading::flat, Reflection::phong},
                 {"gouraud", Shading::gouraud, Reflection::phong},
                 {"phong", Shading::phong, Reflection::phong},
                 {"blinn_phong", Shading::phong, Reflection::blinn_phong}};
    for (const auto& mode : modes)
        for (const int lights : {1, 4, 8})
            for (const Isa isa : isas) {
                const std::string name =
                    std::string("shade/") + mode.name + "/lights:" + std::to_string(lights) + "/" + to_string(isa);
                benchmark::RegisterBenchmark(name.c_str(), shade_benchmark, isa, mode.shading, mode.reflection,
                                             LightingCase{.count = lights})
                    ->Unit(benchmark::kMicrosecond);
            }
    // One factor at a time away from shade/phong/lights:4 (point lights, an
    // integer shininess, linear color, one-sided), so each line is that
    // factor's cost.
    const struct {
        const char* name;
        LightingCase lighting;
    } cases[] = {{"point", {.count = 4}},
                 {"directional", {.type = LightType::directional, .count = 4}},
                 {"spot", {.type = LightType::spot, .count = 4}},
                 {"shininess:32.5", {.count = 4, .shininess = 32.5f}},
                 {"srgb", {.count = 4, .srgb = true}},
                 {"two_sided", {.count = 4, .two_sided = true}}};
    for (const auto& c : cases)
        for (const Isa isa : isas) {
            const std::string name = std::string("shade_case/phong/lights:4/") + c.name + "/" + to_string(isa);
            benchmark::RegisterBenchmark(name.c_str(), shade_benchmark, isa, Shading::phong, Reflection::phong,
                                         c.lighting)
                ->Unit(benchmark::kMicrosecond);
        }
    for (const int area : {1, 4, 16, 64, 256, 4096})
        for (const Isa isa : isas) {
            const std::string name = "rasterize/area:" + std::to_string(area) + "/" + to_string(isa);
            benchmark::RegisterBenchmark(name.c_str(), rasterize_benchmark, isa, area)->Unit(benchmark::kMicrosecond);
            const std::string depth_name = "rasterize_depth/area:" + std::to_string(area) + "/" + to_string(isa);
            benchmark::RegisterBenchmark(depth_name.c_str(), rasterize_depth_benchmark, isa, area)
                ->Unit(benchmark::kMicrosecond);
        }
}

}  // namespace raster::bench
