// write_png of a rendered frame (the default scene) at 512x512 and
// 1920x1080: PNG encoding is part of every CLI run and of the time to a
// first image. Wall time (UseRealTime), since large images are deflated on
// several threads.
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "benchmarks.hpp"
#include "raster/image_io.hpp"
#include "raster/scene.hpp"

namespace fs = std::filesystem;

namespace raster::bench {

void register_png_benchmarks() {
    for (const auto& [width, height] : {std::pair{512, 512}, std::pair{1920, 1080}}) {
        const std::string name = "write_png/" + std::to_string(width) + "x" + std::to_string(height);
        benchmark::RegisterBenchmark(name.c_str(), [width = width, height = height](benchmark::State& state) {
            Scene scene = load_scene(fs::path(RASTER_SOURCE_DIR) / "demos/scenes/default.json");
            scene.image.width = width;
            scene.image.height = height;
            Renderer renderer(width, height);
            draw_scene(renderer, scene);
            const fs::path file = fs::temp_directory_path() / ("raster_png_bench_" + std::to_string(width) + ".png");
            for (auto _ : state) write_png(renderer.framebuffer(), file);
            state.counters["bytes"] = double(fs::file_size(file));
            fs::remove(file);
        })->Unit(benchmark::kMillisecond)->UseRealTime();
    }
}

}  // namespace raster::bench
