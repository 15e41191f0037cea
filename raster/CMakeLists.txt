add_library(raster
  pipeline/transform.cpp
  pipeline/lighting.cpp
  pipeline/render_target.cpp
  pipeline/isa/scalar.cpp
  pipeline/dispatch.cpp
  pipeline/framebuffer.cpp
  pipeline/vertex.cpp
  pipeline/clip.cpp
  pipeline/setup.cpp
  pipeline/bin.cpp
  pipeline/renderer.cpp
  scene/scene_json.cpp
  scene/obj.cpp
  scene/primitives.cpp
  scene/draw_scene.cpp
  io/png.cpp
)
add_library(Raster::raster ALIAS raster)
if(RASTER_SIMD)
  target_sources(raster PRIVATE pipeline/isa/sse4.cpp pipeline/isa/avx2.cpp pipeline/isa/avx512.cpp)
  set_source_files_properties(pipeline/isa/sse4.cpp PROPERTIES COMPILE_OPTIONS "${RASTER_SSE4_FLAGS};${RASTER_ISA_OPTIMIZE}")
  set_source_files_properties(pipeline/isa/avx2.cpp PROPERTIES COMPILE_OPTIONS "${RASTER_AVX2_FLAGS};${RASTER_ISA_OPTIMIZE}")
  set_source_files_properties(pipeline/isa/avx512.cpp PROPERTIES COMPILE_OPTIONS "${RASTER_AVX512_FLAGS};${RASTER_ISA_OPTIMIZE}")
endif()
target_compile_definitions(raster PRIVATE RASTER_SIMD=$<BOOL:${RASTER_SIMD}>)
target_include_directories(raster
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${STB_INCLUDE_DIR})
target_link_libraries(raster PUBLIC glm::glm PRIVATE raster_math raster_build_flags nlohmann_json::nlohmann_json)
configure_file(include/raster/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/raster/version.hpp @ONLY)
target_include_directories(raster PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
