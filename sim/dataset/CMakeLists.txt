trisense_library(NAME sim_dataset
  SOURCES simulate.cc tssm_truth.cc
  PUBLIC_DEPS trisense_sim_scenario trisense_sim_camera trisense_sim_trajectory trisense_core_io
  PRIVATE_DEPS trisense_sim_world trisense_sim_encoder trisense_sim_gpr
    nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
