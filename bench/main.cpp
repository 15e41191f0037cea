// raster_bench: run with --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true for the README's medians.
#include <benchmark/benchmark.h>

#include "benchmarks.hpp"

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    raster::bench::register_backend_benchmarks();
    raster::bench::register_frame_benchmarks();
    raster::bench::register_fill_benchmarks();
    raster::bench::register_png_benchmarks();
    raster::bench::register_texture_benchmarks();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
