find_package(doctest CONFIG REQUIRED)
find_package(Threads REQUIRED)

# The doctest runner (main.cpp), compiled once for every test executable:
# doctest's implementation is the slowest file of each to compile.
add_library(raster_test_main OBJECT main.cpp)
target_link_libraries(raster_test_main PRIVATE raster raster_build_flags doctest::doctest)

add_executable(raster_tests
  stb_image.cpp
  test_scene.cpp
  test_obj.cpp
  test_mesh_files.cpp
  test_gltf.cpp
  test_obj_mtl.cpp
  test_primitives.cpp
  test_images.cpp
  test_transform.cpp
  test_camera.cpp
  test_buffer_io.cpp
  test_outputs.cpp
  test_clip.cpp
  test_setup.cpp
  test_project.cpp
  test_raster.cpp
  test_lighting.cpp
  test_sampling.cpp
  test_surface.cpp
  test_blend.cpp
  test_oracle.cpp
  test_shadows.cpp
  test_api.cpp
  test_dispatch.cpp
  test_lanes.cpp
  test_backends.cpp
  isa/lanes_scalar.cpp
  test_threads.cpp
  test_hostile.cpp
  test_image_io.cpp
  test_deflate.cpp
  test_checksums.cpp
  test_input_limits.cpp
  test_batch.cpp
  test_bounds.cpp
  test_lights.cpp
  test_view.cpp
)
# The lane tests of each SIMD width are compiled with that ISA's flags only,
# like the backends (raster/CMakeLists.txt).
if(RASTER_SIMD)
  target_sources(raster_tests PRIVATE isa/lanes_sse4.cpp isa/lanes_avx2.cpp isa/lanes_avx512.cpp)
  set_source_files_properties(isa/lanes_sse4.cpp PROPERTIES COMPILE_OPTIONS "${RASTER_SSE4_FLAGS}")
  set_source_files_properties(isa/lanes_avx2.cpp PROPERTIES COMPILE_OPTIONS "${RASTER_AVX2_FLAGS}")
  set_source_files_properties(isa/lanes_avx512.cpp PROPERTIES COMPILE_OPTIONS "${RASTER_AVX512_FLAGS}")
endif()
target_include_directories(raster_tests PRIVATE ${PROJECT_SOURCE_DIR}/raster ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(raster_tests PRIVATE raster_test_main raster_internal raster_test_support raster_math raster_build_flags doctest::doctest
  nlohmann_json::nlohmann_json ZLIB::ZLIB Threads::Threads)
target_compile_definitions(raster_tests PRIVATE
  RASTER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RASTER_SIMD=$<BOOL:${RASTER_SIMD}>)
# Under ASan or TSan the allocator and the address space are the
# sanitizer's: the tests that measure them are skipped (GCC defines
# __SANITIZE_ADDRESS__ for this, clang 14 does not).
if(RASTER_SANITIZE MATCHES "address|thread")
  target_compile_definitions(raster_tests PRIVATE RASTER_SANITIZER_ALLOCATOR)
endif()

# The whole suite once per ISA (RASTER_ISA picks the backend every
# Renderer and the differential tests use); a CPU without the ISA makes
# main.cpp exit with 77, reported as skipped.
set(raster_test_isas scalar)
if(RASTER_SIMD)
  list(APPEND raster_test_isas sse4 avx2 avx512)
endif()
foreach(isa IN LISTS raster_test_isas)
  add_test(NAME unit_${isa} COMMAND raster_tests)
  set_tests_properties(unit_${isa} PROPERTIES ENVIRONMENT RASTER_ISA=${isa} SKIP_RETURN_CODE 77)
endforeach()

# No inline function shared with the other ISAs is emitted by a SIMD backend
# (the hazard tests/test_dispatch.cpp checks at run time, here for every
# symbol).
if(RASTER_SIMD)
  add_test(NAME isa_symbols COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
    "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:raster_core>,|>" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_isa_symbols.cmake)
endif()

# `raster --version` starts with the project's version (docs/api.md, "Versions and ABI").
string(REPLACE "." "\\." raster_version_regex ${PROJECT_VERSION})
add_test(NAME cli_version COMMAND raster_cli --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "^raster ${raster_version_regex}( |\n)")

# Whether a file is a whole, non-blank PNG: for the demos' and the batch's outputs.
add_executable(check_png check_png.cpp)
target_include_directories(check_png SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(check_png PRIVATE raster_build_flags)

if(RASTER_BUILD_DEMOS)
  include(demos.cmake)
endif()

# Parity with Mesa's llvmpipe: only where bench/llvmpipe found OSMesa.
if(TARGET raster_llvmpipe_gl)
  add_executable(raster_parity_tests test_llvmpipe_parity.cpp)
  target_link_libraries(raster_parity_tests PRIVATE raster_test_main raster raster_llvmpipe_gl raster_build_flags doctest::doctest)
  # scene_files.hpp only: this test links the public library, not raster_test_support's internals.
  target_include_directories(raster_parity_tests PRIVATE support)
  target_compile_definitions(raster_parity_tests PRIVATE
    RASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RASTER_PARITY_OUT="${CMAKE_BINARY_DIR}/parity")
  add_test(NAME llvmpipe_parity COMMAND raster_parity_tests)
  set_tests_properties(llvmpipe_parity PROPERTIES
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-osmesa.supp")
endif()

# The thread suite also runs on its own, from an executable of just it, so
# that the tsan preset compiles and runs only it.
add_executable(raster_thread_tests test_threads.cpp)
target_include_directories(raster_thread_tests PRIVATE ${PROJECT_SOURCE_DIR}/raster ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(raster_thread_tests PRIVATE raster_test_main raster_internal raster_test_support raster_build_flags
  doctest::doctest Threads::Threads)
target_compile_definitions(raster_thread_tests PRIVATE RASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME threads COMMAND raster_thread_tests)

# Its own executable: it replaces the global operator new to count allocations.
add_executable(raster_alloc_tests test_allocations.cpp)
target_include_directories(raster_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(raster_alloc_tests PRIVATE raster_test_main raster raster_build_flags doctest::doctest)
target_compile_definitions(raster_alloc_tests PRIVATE RASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME allocations COMMAND raster_alloc_tests)

# The CLI's malloc tuning: its own executable, as it changes the process's malloc.
add_executable(raster_tune_malloc_test test_tune_malloc.cpp)
target_include_directories(raster_tune_malloc_test PRIVATE ${PROJECT_SOURCE_DIR}/cli)
target_link_libraries(raster_tune_malloc_test PRIVATE raster_build_flags)
if(RASTER_SANITIZE MATCHES "address|thread")
  target_compile_definitions(raster_tune_malloc_test PRIVATE RASTER_SANITIZER_ALLOCATOR)
endif()
add_test(NAME cli_tune_malloc COMMAND raster_tune_malloc_test)
set_tests_properties(cli_tune_malloc PROPERTIES SKIP_RETURN_CODE 77)

# The CLI's command line (tests/cli_args.sh).
foreach(case help equals size counts view view_errors outputs samples)
  add_test(NAME cli_args_${case}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_args.sh $<TARGET_FILE:raster_cli> ${PROJECT_SOURCE_DIR} ${case})
endforeach()

# The CLI's output path is left untouched by every failure (tests/cli_output.sh).
set(cli_output_cases refused_scene missing_folder output_is_folder full_disk char_device full_device fifo symlink
  read_only_file stdout other_extension png_mode)
# Under sanitizers the address-space limit would stop the sanitizer runtime itself.
if(NOT RASTER_SANITIZE)
  list(APPEND cli_output_cases memory_limit)
endif()
foreach(case ${cli_output_cases})
  add_test(NAME cli_output_${case}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_output.sh $<TARGET_FILE:raster_cli> ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(cli_output_${case} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# tools/bench_table.py, which prints the README's performance tables.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME bench_table COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_table.py)
endif()

# `raster batch` killed and resumed, and sharded as Slurm and Kubernetes run it.
foreach(case killed slurm kubernetes)
  add_test(NAME cli_batch_${case}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_batch.sh $<TARGET_FILE:raster_cli> $<TARGET_FILE:check_png>
            ${PROJECT_SOURCE_DIR} ${case})
endforeach()
# The public headers under a strict consumer's warnings, as errors (issue 23
# bug 4): building the tests fails if a header warns. The consumer test
# (tools/consumer-test.sh) checks the installed headers the same way.
add_library(raster_public_headers OBJECT public_headers.cpp)
target_link_libraries(raster_public_headers PRIVATE raster)
target_compile_options(raster_public_headers PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                     -Wsign-conversion -Werror)
add_dependencies(raster_tests raster_public_headers)
