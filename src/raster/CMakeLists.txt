# wake::raster: CPU pictures of a scene (top and side views) and PNG output via stb.
add_library(wake_raster image.cpp views.cpp)
add_library(wake::raster ALIAS wake_raster)
wake_module_include_root(wake_raster raster)
target_link_libraries(wake_raster PRIVATE PkgConfig::STB)
wake_target_defaults(wake_raster)
