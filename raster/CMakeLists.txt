# The library in three layers, each an object library compiled once: the
# pipeline and the Renderer above it (raster_core), the scene and mesh file
# loaders and batch rendering (raster_scene: nlohmann_json), and image and
# buffer output (raster_image: libdeflate, tinyexr, zlib). Their objects make
# up `raster` (Raster::raster), the one library users link, and in a shared
# build also the static raster_internal the tests link.
set(RASTER_GENERATED_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)

function(raster_layer name)
  add_library(${name} OBJECT ${ARGN})
  # The public headers use C++20 (std::span).
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                     PUBLIC include ${RASTER_GENERATED_INCLUDE_DIR})
  target_link_libraries(${name} PUBLIC glm::glm PRIVATE raster_math raster_args raster_build_flags)
  # As `raster` itself is built: hidden but for RASTER_API, position-independent
  # where it becomes a shared library or the Python module.
  set_target_properties(${name} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(BUILD_SHARED_LIBS)
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_definitions(${name} PRIVATE raster_EXPORTS)  # export.hpp, for Windows' dllexport
  endif()
  target_compile_definitions(${name} PRIVATE RASTER_SIMD=$<BOOL:${RASTER_SIMD}>)
endfunction()

set(raster_core_sources
  pipeline/transform.cpp
  pipeline/lighting.cpp
  pipeline/output_planes.cpp
  pipeline/render_target.cpp
  pipeline/isa/scalar.cpp
  pipeline/dispatch.cpp
  pipeline/framebuffer.cpp
  pipeline/color.cpp
  pipeline/vertex.cpp
  pipeline/project.cpp
  pipeline/clip.cpp
  pipeline/setup.cpp
  pipeline/shadow_map.cpp
  pipeline/assemble.cpp
  pipeline/bin.cpp
  pipeline/batch.cpp
  pipeline/thread_pool.cpp
  pipeline/platform.cpp
  renderer.cpp
)
if(RASTER_SIMD)
  list(APPEND raster_core_sources pipeline/isa/sse4.cpp pipeline/isa/avx2.cpp pipeline/isa/avx512.cpp)
  set_source_files_properties(pipeline/isa/sse4.cpp PROPERTIES COMPILE_OPTIONS "${RASTER_SSE4_FLAGS};${RASTER_ISA_OPTIMIZE}")
  set_source_files_properties(pipeline/isa/avx2.cpp PROPERTIES COMPILE_OPTIONS "${RASTER_AVX2_FLAGS};${RASTER_ISA_OPTIMIZE}")
  set_source_files_properties(pipeline/isa/avx512.cpp PROPERTIES COMPILE_OPTIONS "${RASTER_AVX512_FLAGS};${RASTER_ISA_OPTIMIZE}")
endif()
raster_layer(raster_core ${raster_core_sources})
target_link_libraries(raster_core PRIVATE Threads::Threads)

raster_layer(raster_scene
  scene/scene_json.cpp
  scene/obj.cpp
  scene/mtl.cpp
  scene/ply.cpp
  scene/stl.cpp
  scene/mesh_file.cpp
  scene/model.cpp
  scene/texture.cpp
  scene/gltf.cpp
  scene/tinygltf.cpp
  scene/primitives.cpp
  scene/draw_scene.cpp
  scene/batch.cpp
  scene/batch_jobs.cpp
  scene/bounds.cpp
  scene/lights.cpp
  scene/view.cpp
)
target_link_libraries(raster_scene PRIVATE nlohmann_json::nlohmann_json)
# Nothing reads floating-point exception flags; without the flag, GCC keeps
# the texture packing's compares and conversions scalar (docs/textures.md).
set_source_files_properties(scene/texture.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
target_include_directories(raster_scene SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR} ${STB_INCLUDE_DIR}/..)

raster_layer(raster_image
  io/checksum.cpp
  io/deflate.cpp
  io/output_file.cpp
  io/png.cpp
  io/npy.cpp
  io/exr.cpp
  io/camera_json.cpp
  io/buffer_files.cpp
)
target_include_directories(raster_image SYSTEM PRIVATE ${TINYEXR_INCLUDE_DIR} ${LIBDEFLATE_INCLUDE_DIR})

set(raster_layers raster_core raster_scene raster_image)

# A library of the layers' objects: `raster` itself, and in a shared build
# the static copy the tests link (below). ARGN: the library type, if any.
# Only glm is part of the interface (the public headers use its types); the
# libraries the layers use are linked here, where a static library lists
# them for its users (RasterConfig.cmake, raster.pc).
function(raster_library name)
  add_library(${name} ${ARGN})
  foreach(layer ${raster_layers})
    target_sources(${name} PRIVATE $<TARGET_OBJECTS:${layer}>)
  endforeach()
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_link_libraries(${name} PUBLIC glm::glm PRIVATE Threads::Threads ZLIB::ZLIB)
  # libdeflate: the PNG writer's checksums and its small mode. The installed
  # static library names it as -ldeflate (RasterConfig.cmake, raster.pc).
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:${LIBDEFLATE_LIBRARY}> $<INSTALL_INTERFACE:deflate>)
endfunction()

raster_library(raster)
add_library(Raster::raster ALIAS raster)

# The public headers: these and the two generated below are what
# `cmake --install` copies to include/raster/ (cmake/RasterInstall.cmake).
get_target_property(raster_type raster TYPE)
if(raster_type STREQUAL "SHARED_LIBRARY")
  set(RASTER_SHARED 1)
else()
  set(RASTER_SHARED 0)
endif()
configure_file(include/raster/version.hpp.in ${RASTER_GENERATED_INCLUDE_DIR}/raster/version.hpp @ONLY)
configure_file(include/raster/export.hpp.in ${RASTER_GENERATED_INCLUDE_DIR}/raster/export.hpp @ONLY)
target_sources(raster PUBLIC FILE_SET HEADERS
  BASE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include ${RASTER_GENERATED_INCLUDE_DIR}
  FILES
    include/raster/batch.hpp
    include/raster/bounds.hpp
    include/raster/buffer_io.hpp
    include/raster/error.hpp
    include/raster/framebuffer.hpp
    include/raster/image_io.hpp
    include/raster/isa.hpp
    include/raster/limits.hpp
    include/raster/mesh_io.hpp
    include/raster/renderer.hpp
    include/raster/scene.hpp
    include/raster/types.hpp
    include/raster/view.hpp
    ${RASTER_GENERATED_INCLUDE_DIR}/raster/export.hpp
    ${RASTER_GENERATED_INCLUDE_DIR}/raster/version.hpp)

# Hidden by default: only what the headers mark RASTER_API is exported. The
# version and soname are set with the rest of the ABI policy in
# cmake/RasterInstall.cmake.
set_target_properties(raster PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The unit tests and raster_bench call internals (raster/pipeline/) that a
# shared libraster hides, so in a shared build they link a static library
# of the same objects (not compiled again), and in a static build libraster
# itself.
if(BUILD_SHARED_LIBS AND (RASTER_BUILD_TESTS OR RASTER_BUILD_BENCH))
  raster_library(raster_internal STATIC)
  target_include_directories(raster_internal PUBLIC include ${RASTER_GENERATED_INCLUDE_DIR})
else()
  add_library(raster_internal ALIAS raster)
endif()
