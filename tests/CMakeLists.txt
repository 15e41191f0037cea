find_package(doctest CONFIG REQUIRED)

add_executable(raster_tests
  main.cpp
  test_scene.cpp
  test_obj.cpp
  test_primitives.cpp
  test_images.cpp
  test_threads.cpp
)
target_include_directories(raster_tests PRIVATE ${PROJECT_SOURCE_DIR}/raster ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(raster_tests PRIVATE raster raster_math raster_build_flags doctest::doctest
  nlohmann_json::nlohmann_json)
target_compile_definitions(raster_tests PRIVATE
  RASTER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The thread suite runs on its own too, so the tsan preset can run just it.
add_test(NAME unit COMMAND raster_tests -tse=threads)
add_test(NAME threads COMMAND raster_tests -ts=threads)

# Its own executable: it replaces the global operator new to count allocations.
add_executable(raster_alloc_tests main.cpp test_allocations.cpp)
target_include_directories(raster_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(raster_alloc_tests PRIVATE raster raster_build_flags doctest::doctest)
target_compile_definitions(raster_alloc_tests PRIVATE RASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME allocations COMMAND raster_alloc_tests)
