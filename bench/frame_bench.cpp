// Whole frames (begin_frame, every draw, end_frame) per ISA, on one thread
// (RendererConfig::threads = 1): each test scene and the demo scene at
// 1920x1080 (frame_1080p/), and the benchmark scenes smaller than 1080p (the
// scanned and CAD meshes of bench/models/, bunny_512) at their own size
// (frame_native/). Times are the benchmark thread's CPU time, steadier than
// wall time on a shared machine, which would miss the work of any worker
// thread (bench_threads times threads, in wall time).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "benchmarks.hpp"
#include "raster/scene.hpp"
#include "scene_files.hpp"

namespace fs = std::filesystem;

namespace raster::bench {

namespace {

// `at_1080p`: drawn at 1920x1080 whatever the scene's own size. `outputs`:
// the extra outputs each frame computes (FrameSetup::outputs), `suffix`
// their name in the benchmark's.
void register_scene(const fs::path& path, const char* family, bool at_1080p, OutputRequest outputs = {},
                    const std::string& suffix = "") {
    for (const Isa isa : isas) {
        const std::string name = std::string(family) + "/" + path.stem().string() + suffix + "/" + to_string(isa);
        benchmark::RegisterBenchmark(name.c_str(), [path, isa, at_1080p, outputs](benchmark::State& state) {
            if (!isa_available(isa)) {
                state.SkipWithError("ISA not available");
                return;
            }
            Scene scene = load_scene(path);
            if (at_1080p) {
                scene.image.width = 1920;
                scene.image.height = 1080;
            }
            Renderer renderer(scene.image.width, scene.image.height, {.isa = isa, .threads = 1});
            for (auto _ : state) {
                draw_scene(renderer, scene, true, outputs);
                benchmark::DoNotOptimize(renderer.framebuffer().color());
            }
            state.counters["pixels_shaded"] = double(renderer.stats().pixels_shaded);
            state.counters["frames"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
        })->Unit(benchmark::kMillisecond);
    }
}

// The benchmark scenes below 1920x1080: the sizes of users' scans and CAD
// parts. The 1080p ones (large procedural meshes, full-screen fill) are
// timed by bench_threads and bench/compare, and one scalar frame of them
// takes seconds.
bool below_1080p(const fs::path& path) {
    const Scene scene = load_scene(path);
    return std::int64_t(scene.image.width) * scene.image.height < 1920 * 1080;
}

}  // namespace

void register_frame_benchmarks() {
    const fs::path root = RASTER_SOURCE_DIR;
    register_scene(root / "demos/scenes/default.json", "frame_1080p", true);
    for (const fs::path& path : test::scene_files(root / "tests/scenes")) register_scene(path, "frame_1080p", true);
    for (const fs::path& path : test::scene_files(root / "bench/scenes"))
        if (below_1080p(path)) register_scene(path, "frame_native", false);
    // The cost of the extra outputs (docs/outputs.md, "Cost"): a frame with
    // depth and object ids against the same frame without.
    const fs::path sphere = root / "bench/scenes/sphere_262k.json";
    register_scene(sphere, "frame_outputs", false, {}, "/color");
    register_scene(sphere, "frame_outputs", false, {.depth = true, .object_id = true}, "/depth+object_id");
}

}  // namespace raster::bench
