add_executable(raster_cli main.cpp)
set_target_properties(raster_cli PROPERTIES OUTPUT_NAME raster)
target_link_libraries(raster_cli PRIVATE raster raster_build_flags)
