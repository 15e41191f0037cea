# libFuzzer targets (RASTER_BUILD_FUZZERS, the `fuzz` preset). Everything they
# link is built with -fsanitize=fuzzer-no-link (coverage feedback, see the
# top-level CMakeLists.txt); only the targets link libFuzzer's main.
# tools/fuzz.sh builds and runs them over the seed corpus in corpus/<name>/.
foreach(name scene obj geometry jobs ply stl gltf obj_mtl)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE raster raster_build_flags)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# The JOBS reader and the OBJ reader with injected files are internal to the
# library (raster/scene/batch_jobs.hpp, mtl.hpp).
target_include_directories(fuzz_jobs PRIVATE ${PROJECT_SOURCE_DIR}/raster)
target_include_directories(fuzz_obj_mtl PRIVATE ${PROJECT_SOURCE_DIR}/raster)
target_link_libraries(fuzz_jobs PRIVATE nlohmann_json::nlohmann_json)
