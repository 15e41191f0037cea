# The llvmpipe reference renderer (docs/llvmpipe.md): optional, built only
# when Mesa's OSMesa is found, and never linked into the library.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
option(RASTER_BUILD_LLVMPIPE "Build the llvmpipe (OSMesa) reference renderer and its parity test" ${OSMESA_FOUND})
if(NOT RASTER_BUILD_LLVMPIPE)
  return()
endif()
if(NOT OSMESA_FOUND)
  message(FATAL_ERROR "RASTER_BUILD_LLVMPIPE is ON but pkg-config finds no osmesa (Debian: libosmesa6-dev)")
endif()
message(STATUS "llvmpipe reference renderer: OSMesa ${OSMESA_VERSION}")

add_library(raster_llvmpipe_gl STATIC
  shaders.cpp
  gl_renderer.cpp
)
target_include_directories(raster_llvmpipe_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raster_llvmpipe_gl PUBLIC raster PRIVATE PkgConfig::OSMESA raster_build_flags)

add_executable(raster_llvmpipe main.cpp)
set_target_properties(raster_llvmpipe PROPERTIES OUTPUT_NAME raster-llvmpipe)
target_link_libraries(raster_llvmpipe PRIVATE raster_llvmpipe_gl raster_build_flags)
# cli/command_line.hpp: the command line shared with `raster render`.
target_include_directories(raster_llvmpipe PRIVATE ${PROJECT_SOURCE_DIR}/cli)
