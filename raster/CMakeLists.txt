add_library(raster
  pipeline/transform.cpp
  pipeline/lighting.cpp
  pipeline/render_target.cpp
  pipeline/isa/scalar.cpp
  pipeline/framebuffer.cpp
  pipeline/vertex.cpp
  pipeline/clip.cpp
  pipeline/setup.cpp
  pipeline/assemble.cpp
  pipeline/bin.cpp
  pipeline/thread_pool.cpp
  pipeline/renderer.cpp
  scene/scene_json.cpp
  scene/obj.cpp
  scene/primitives.cpp
  scene/draw_scene.cpp
  io/png.cpp
)
add_library(Raster::raster ALIAS raster)
target_include_directories(raster
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${STB_INCLUDE_DIR})
target_link_libraries(raster PUBLIC glm::glm Threads::Threads
  PRIVATE raster_math raster_build_flags nlohmann_json::nlohmann_json)
configure_file(include/raster/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/raster/version.hpp @ONLY)
target_include_directories(raster PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
