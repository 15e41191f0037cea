find_package(doctest CONFIG REQUIRED)

add_executable(raster_tests
  main.cpp
  test_scene.cpp
  test_obj.cpp
  test_primitives.cpp
  test_images.cpp
)
target_include_directories(raster_tests PRIVATE ${PROJECT_SOURCE_DIR}/raster ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(raster_tests PRIVATE raster raster_math raster_build_flags doctest::doctest
  nlohmann_json::nlohmann_json)
target_compile_definitions(raster_tests PRIVATE
  RASTER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_test(NAME unit COMMAND raster_tests)

# Parity with Mesa's llvmpipe: only where bench/llvmpipe found OSMesa.
if(TARGET raster_llvmpipe_gl)
  add_executable(raster_parity_tests main.cpp test_llvmpipe_parity.cpp)
  target_link_libraries(raster_parity_tests PRIVATE raster raster_llvmpipe_gl raster_build_flags doctest::doctest)
  target_compile_definitions(raster_parity_tests PRIVATE
    RASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RASTER_PARITY_OUT="${CMAKE_BINARY_DIR}/parity")
  add_test(NAME llvmpipe_parity COMMAND raster_parity_tests)
  set_tests_properties(llvmpipe_parity PROPERTIES
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-osmesa.supp")
endif()
