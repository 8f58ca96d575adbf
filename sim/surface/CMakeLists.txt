trisense_library(NAME sim_surface
  SOURCES deck_surface.cc
  PUBLIC_DEPS trisense_sim_scenario Eigen3::Eigen)
