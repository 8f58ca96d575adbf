trisense_library(NAME sim_trajectory
  SOURCES cart_path.cc cart_motion.cc
  PUBLIC_DEPS trisense_sim_scenario trisense_sim_surface trisense_core_geometry)
