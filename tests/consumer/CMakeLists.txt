cmake_minimum_required(VERSION 3.25)
project(bunny LANGUAGES CXX)

# Finds the Raster installed under CMAKE_PREFIX_PATH (or a system prefix).
find_package(Raster 0.1 REQUIRED)

add_executable(bunny main.cpp)
target_link_libraries(bunny PRIVATE Raster::raster)
# Raster_DATA_DIR is the installed folder of the bunny and the default scene.
target_compile_definitions(bunny PRIVATE RASTER_DATA_DIR="${Raster_DATA_DIR}")
