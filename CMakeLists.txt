cmake_minimum_required(VERSION 3.25)
project(Raster VERSION 0.1.0 DESCRIPTION "A SIMD software rasterizer" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RASTER_WERROR "Treat warnings as errors" OFF)
option(RASTER_BUILD_TESTS "Build the tests" ON)
option(RASTER_BUILD_BENCH "Build the benchmarks" ON)
option(RASTER_BUILD_DEMOS "Build the demos" ON)
option(BUILD_SHARED_LIBS "Build libraster as a shared library (default: static)" OFF)
option(RASTER_BUILD_PYTHON "Build the Python package (python/; needs pybind11 and Python_EXECUTABLE)" OFF)
option(RASTER_SIMD "Build the SSE4.1, AVX2 and AVX-512 backends (x86-64); OFF leaves the scalar one" ON)

# Per-ISA compile flags, applied to single source files only (the backends
# in raster/pipeline/isa/ and their tests), never to a whole target.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(RASTER_X86_64 ON)
else()
  set(RASTER_X86_64 OFF)
endif()
if(RASTER_SIMD AND NOT RASTER_X86_64)
  message(STATUS "RASTER_SIMD: ${CMAKE_SYSTEM_PROCESSOR} is not x86-64, building the scalar backend only")
  set(RASTER_SIMD OFF)
endif()
set(RASTER_SSE4_FLAGS -msse4.1)
set(RASTER_AVX2_FLAGS -mavx2 -mfma)
set(RASTER_AVX512_FLAGS -mavx512f -mavx512bw -mavx512dq -mavx512vl)
# The backends are compiled optimized in every configuration: at -O0 GCC
# emits out-of-line copies of the std accessors the kernel calls
# (std::span::begin, std::vector::data), weak symbols the linker may then
# share with other ISAs' translation units (tests/check_isa_symbols.cmake).
set(RASTER_ISA_OPTIMIZE $<$<CONFIG:Debug>:-O2>)
option(RASTER_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

# Warnings and floating-point rules are INTERFACE targets, never global flags.
# -ffp-contract=off: no silent fused multiply-adds, so depth (computed with
# the same float operations in every backend) is bit-identical across ISAs.
add_library(raster_build_flags INTERFACE)
target_compile_options(raster_build_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off
  $<$<BOOL:${RASTER_WERROR}>:-Werror>)

set(RASTER_SANITIZE "" CACHE STRING "Sanitizers to build everything with: address,undefined or thread")
if(RASTER_SANITIZE)
  target_compile_options(raster_build_flags INTERFACE
    -fsanitize=${RASTER_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(raster_build_flags INTERFACE -fsanitize=${RASTER_SANITIZE})
endif()

# libFuzzer's coverage feedback must reach the library, not only the targets.
if(RASTER_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RASTER_BUILD_FUZZERS needs clang (libFuzzer); configure with the fuzz preset "
                        "or -DCMAKE_CXX_COMPILER=clang++")
  endif()
  target_compile_options(raster_build_flags INTERFACE -fsanitize=fuzzer-no-link)
  # The fuzzers' time is fixed and the backends' kernels are a small part of
  # what their inputs reach: the backends call the runtime's address checks
  # instead of inlining them, which compiles them in 60% of the time
  # (README, after the two commands).
  if(RASTER_SANITIZE MATCHES "address")
    list(APPEND RASTER_ISA_OPTIMIZE -mllvm -asan-instrumentation-with-call-threshold=0)
  endif()
endif()

find_package(Threads REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
# zlib: the library's OpenEXR writer (tinyexr) ZIP-compresses with it; the
# tests and benchmarks also check our PNGs, deflate and checksums against it.
# The PNG writer does not use it (README, "Dependencies"). The statically
# linked raster command (cli/CMakeLists.txt) can only link zlib's archive.
# The Python module links the static library into a shared object.
if(RASTER_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
if(NOT BUILD_SHARED_LIBS AND NOT RASTER_SANITIZE AND NOT RASTER_BUILD_PYTHON
   AND (NOT DEFINED RASTER_STATIC_CLI OR RASTER_STATIC_CLI))
  set(ZLIB_USE_STATIC_LIBS ON)
endif()
find_package(ZLIB REQUIRED)
# libdeflate (Debian's libdeflate-dev): the PNG writer's CRC-32 and Adler-32
# and its small mode (README, "PNG output"). It has no CMake package; the
# static raster command needs its archive, as for zlib.
find_path(LIBDEFLATE_INCLUDE_DIR libdeflate.h REQUIRED)
if(ZLIB_USE_STATIC_LIBS)
  find_library(LIBDEFLATE_LIBRARY NAMES libdeflate.a deflate REQUIRED)
else()
  find_library(LIBDEFLATE_LIBRARY NAMES deflate REQUIRED)
endif()
# tinyexr's header holds its implementation, compiled into raster/io/exr.cpp.
find_path(TINYEXR_INCLUDE_DIR tinyexr.h REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
# tinygltf (Debian 2.7.0) likewise: its implementation is compiled into
# raster/scene/tinygltf.cpp, with our own image decoding and file access.
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)

add_subdirectory(math)
add_subdirectory(args)
add_subdirectory(raster)
add_subdirectory(cli)
if(RASTER_BUILD_DEMOS)
  add_subdirectory(demos)
endif()
# Before tests/: the parity test is registered only if its target exists.
if(RASTER_BUILD_BENCH)
  add_subdirectory(bench/llvmpipe)
endif()

include(cmake/RasterInstall.cmake)

if(RASTER_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(RASTER_BUILD_TESTS OR RASTER_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()

if(RASTER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(RASTER_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(RASTER_BUILD_PYTHON)
  add_subdirectory(python)
endif()
