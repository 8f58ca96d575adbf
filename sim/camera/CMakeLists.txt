trisense_library(NAME sim_camera
  SOURCES cart_shadow.cc embree_scene.cc renderer.cc
  PUBLIC_DEPS trisense_sim_world trisense_core_geometry trisense_core_io embree
  PRIVATE_DEPS OpenMP::OpenMP_CXX)
