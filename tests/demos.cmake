# Tests of the demos (demos/): their shared helpers, and every demo run at a
# small size into a fresh folder under the build dir, its pictures checked to
# exist and show rendered shading (check_png). Included when the demos are built.
add_executable(demo_common_tests test_demo_common.cpp)
target_link_libraries(demo_common_tests PRIVATE raster_test_main raster_demo_common raster_build_flags doctest::doctest)
add_test(NAME demo_common COMMAND demo_common_tests)

# A caption-only sheet has under 10 colors (background, three text colors);
# a rendered, shaded panel has far more than this.
set(RASTER_DEMO_MIN_COLORS 64)

function(raster_demo_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "ARGS;EXPECT")
  list(JOIN arg_ARGS "," args)
  list(JOIN arg_EXPECT "," expect)
  add_test(NAME demo_${name}
    COMMAND ${CMAKE_COMMAND} -DDEMO=$<TARGET_FILE:raster-demo-${name}> -DCHECK=$<TARGET_FILE:check_png>
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/demo-out/${name} -DARGS=${args} -DEXPECT=${expect}
      -DMIN_COLORS=${RASTER_DEMO_MIN_COLORS} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_demo.cmake)
endfunction()

raster_demo_test(shading ARGS --small EXPECT shading.png)
raster_demo_test(lights ARGS --small EXPECT lights.png)
raster_demo_test(shadows ARGS --small EXPECT shadows.png)
raster_demo_test(reflection ARGS --small EXPECT reflection_spheres.png reflection_bunny.png)
raster_demo_test(two-sided ARGS --small EXPECT two_sided.png)
raster_demo_test(turntable ARGS --small --frames 3
  EXPECT turntable/frame_0000.png turntable/frame_0001.png turntable/frame_0002.png)
raster_demo_test(embed EXPECT embed.png)
raster_demo_test(models ARGS --small EXPECT models.png)
raster_demo_test(antialias ARGS --small EXPECT antialias.png bunny_transparent.png)
raster_demo_test(outputs ARGS --small EXPECT outputs.png)

# The shared command line, on every demo.
foreach(name shading lights shadows reflection two-sided turntable embed models antialias outputs)
  foreach(case help unknown out_is_file)
    add_test(NAME demo_cli_${name}_${case}
      COMMAND ${CMAKE_COMMAND} -DDEMO=$<TARGET_FILE:raster-demo-${name}>
        -DWORK=${CMAKE_CURRENT_BINARY_DIR}/demo-cli/${name}-${case} -DCASE=${case}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/demo_cli.cmake)
  endforeach()
endforeach()

add_test(NAME readme_embed
  COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md -DSOURCE=${PROJECT_SOURCE_DIR}/demos/embed.cpp
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_embed.cmake)

# check_png itself must refuse what it is there to catch.
add_test(NAME check_png_refuses_missing COMMAND check_png ${CMAKE_CURRENT_BINARY_DIR}/no-such-file.png)
add_test(NAME check_png_refuses_blank COMMAND check_png ${CMAKE_CURRENT_SOURCE_DIR}/data/blank_8x8.png)
set_tests_properties(check_png_refuses_missing PROPERTIES PASS_REGULAR_EXPRESSION "cannot read a PNG")
set_tests_properties(check_png_refuses_blank PROPERTIES PASS_REGULAR_EXPRESSION "has 1 distinct colors, expected at least 2")
