trisense_library(NAME sim_world
  SOURCES deck_texture.cc point_bounds.cc world.cc
  PUBLIC_DEPS trisense_sim_scenario trisense_sim_surface trisense_core_io Eigen3::Eigen)
