# Google Benchmark: shading and rasterization throughput of each backend and
# whole frames of the test scenes, PNG writing (README, "Performance").
find_package(benchmark REQUIRED)

add_executable(raster_bench main.cpp backend_bench.cpp fill_bench.cpp frame_bench.cpp png_bench.cpp texture_bench.cpp)
# pipeline_test_util.hpp and scene_files.hpp are shared with the tests (tests/support/).
target_include_directories(raster_bench PRIVATE ${PROJECT_SOURCE_DIR}/raster)
target_link_libraries(raster_bench PRIVATE raster_internal raster_test_support raster_math raster_build_flags
  benchmark::benchmark ZLIB::ZLIB)
target_compile_definitions(raster_bench PRIVATE RASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_threads bench_threads.cpp)
target_link_libraries(bench_threads PRIVATE raster raster_build_flags benchmark::benchmark)
target_compile_definitions(bench_threads PRIVATE RASTER_BENCH_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes")

# Every benchmark once (tests/bench_smoke.cmake, about 9 s): optimized
# builds only, where it is fast (the sanitizer presets build no benchmarks).
if(RASTER_BUILD_TESTS AND NOT RASTER_SANITIZE AND CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
  add_test(NAME bench_smoke COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:raster_bench>
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json -P ${PROJECT_SOURCE_DIR}/tests/bench_smoke.cmake)
  set_tests_properties(bench_smoke PROPERTIES TIMEOUT 120)
endif()
