trisense_library(NAME sim_dataset
  SOURCES simulate.cc
  PUBLIC_DEPS trisense_sim_scenario trisense_core_io
  PRIVATE_DEPS trisense_sim_world trisense_sim_trajectory trisense_sim_camera OpenMP::OpenMP_CXX)
