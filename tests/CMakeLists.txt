find_package(doctest CONFIG REQUIRED)

add_executable(raster_tests
  main.cpp
  test_scene.cpp
  test_obj.cpp
  test_primitives.cpp
  test_images.cpp
  test_transform.cpp
  test_clip.cpp
  test_hostile.cpp
  test_image_io.cpp
  test_input_limits.cpp
)
target_include_directories(raster_tests PRIVATE ${PROJECT_SOURCE_DIR}/raster ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(raster_tests PRIVATE raster raster_math raster_build_flags doctest::doctest
  nlohmann_json::nlohmann_json)
target_compile_definitions(raster_tests PRIVATE
  RASTER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_test(NAME unit COMMAND raster_tests)

# The CLI's output path is left untouched by every failure (tests/cli_output.sh).
set(cli_output_cases refused_scene missing_folder output_is_folder full_disk)
# Under sanitizers the address-space limit would stop the sanitizer runtime itself.
if(NOT RASTER_SANITIZE)
  list(APPEND cli_output_cases memory_limit)
endif()
foreach(case ${cli_output_cases})
  add_test(NAME cli_output_${case}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_output.sh $<TARGET_FILE:raster_cli> ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(cli_output_${case} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
