find_package(doctest CONFIG REQUIRED)
find_package(Threads REQUIRED)

add_executable(raster_tests
  main.cpp
  stb_image.cpp
  test_scene.cpp
  test_obj.cpp
  test_primitives.cpp
  test_images.cpp
  test_transform.cpp
  test_clip.cpp
  test_setup.cpp
  test_raster.cpp
  test_lighting.cpp
  test_oracle.cpp
  test_api.cpp
)
target_include_directories(raster_tests PRIVATE ${PROJECT_SOURCE_DIR}/raster ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(raster_tests PRIVATE raster raster_math raster_build_flags doctest::doctest
  nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(raster_tests PRIVATE
  RASTER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_test(NAME unit COMMAND raster_tests)

# `raster --version` starts with the project's version (docs/api.md, "Versions and ABI").
string(REPLACE "." "\\." raster_version_regex ${PROJECT_VERSION})
add_test(NAME cli_version COMMAND raster_cli --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "^raster ${raster_version_regex}( |\n)")

if(RASTER_BUILD_DEMOS)
  include(demos.cmake)
endif()
