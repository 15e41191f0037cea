# Demo programs (README.md, "Demos"): each writes captioned PNGs to a folder.
# common/ is what they share: the command line, panel rendering and the
# captioned contact sheet. embed.cpp takes only the command line from it.
add_library(raster_demo_common STATIC
  common/canvas.cpp
  common/sheet.cpp
  common/options.cpp
  common/render.cpp
)
target_include_directories(raster_demo_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# SYSTEM: stb_easy_font's unused static functions are not ours to warn about.
target_include_directories(raster_demo_common SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(raster_demo_common PUBLIC raster PRIVATE raster_args raster_build_flags)

function(raster_add_demo name source)
  add_executable(raster-demo-${name} ${source})
  target_link_libraries(raster-demo-${name} PRIVATE raster_demo_common raster_build_flags)
  # Where the demos find the bunny when run with no arguments.
  target_compile_definitions(raster-demo-${name} PRIVATE RASTER_DEMO_MODELS="${CMAKE_CURRENT_SOURCE_DIR}/models")
endfunction()

raster_add_demo(shading shading.cpp)
raster_add_demo(lights lights.cpp)
raster_add_demo(shadows shadows.cpp)
raster_add_demo(reflection reflection.cpp)
raster_add_demo(two-sided two_sided.cpp)
raster_add_demo(turntable turntable.cpp)
raster_add_demo(embed embed.cpp)
raster_add_demo(models models.cpp)
raster_add_demo(antialias antialias.cpp)
raster_add_demo(outputs outputs.cpp)
target_compile_definitions(raster-demo-outputs PRIVATE RASTER_DEMO_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
