# Google Benchmark programs, one per file.
find_package(benchmark REQUIRED)

add_executable(bench_threads bench_threads.cpp)
target_link_libraries(bench_threads PRIVATE raster raster_build_flags benchmark::benchmark)
target_compile_definitions(bench_threads PRIVATE RASTER_BENCH_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
