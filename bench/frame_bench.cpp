// Whole frames (begin_frame, every draw, end_frame) of each test scene and
// the demo scene at 1920x1080, per ISA, on one thread
// (RendererConfig::threads = 1): times are the benchmark thread's CPU time,
// steadier than wall time on a shared machine, which would miss the work of
// any worker thread (bench_threads times threads, in wall time).
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "benchmarks.hpp"
#include "raster/scene.hpp"

namespace fs = std::filesystem;

namespace raster::bench {

void register_frame_benchmarks() {
    std::vector<fs::path> scenes{fs::path(RASTER_SOURCE_DIR) / "demos/scenes/default.json"};
    for (const auto& entry : fs::directory_iterator(fs::path(RASTER_SOURCE_DIR) / "tests/scenes"))
        if (entry.path().extension() == ".json") scenes.push_back(entry.path());
    for (const fs::path& path : scenes) {
        for (const Isa isa : isas) {
            const std::string name = "frame_1080p/" + path.stem().string() + "/" + to_string(isa);
            benchmark::RegisterBenchmark(name.c_str(), [path, isa](benchmark::State& state) {
                if (!isa_available(isa)) {
                    state.SkipWithError("ISA not available");
                    return;
                }
                Scene scene = load_scene(path);
                scene.image.width = 1920;
                scene.image.height = 1080;
                Renderer renderer(1920, 1080, {.isa = isa, .threads = 1});
                for (auto _ : state) {
                    draw_scene(renderer, scene);
                    benchmark::DoNotOptimize(renderer.framebuffer().color());
                }
                state.counters["Mpix_shaded"] = double(renderer.stats().pixels_shaded) * 1e-6;
                state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
            })->Unit(benchmark::kMillisecond);
        }
    }
}

}  // namespace raster::bench
