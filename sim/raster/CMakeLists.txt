trisense_library(NAME sim_raster
  SOURCES osmesa_rasterizer.cc scene_snapshot.cc
  PUBLIC_DEPS trisense_sim_world trisense_core_geometry trisense_core_io
  PRIVATE_DEPS PkgConfig::OSMESA)
