trisense_library(NAME sim_gpr
  SOURCES gpr_model.cc
  PUBLIC_DEPS trisense_sim_world trisense_sim_scenario Eigen3::Eigen
  PRIVATE_DEPS OpenMP::OpenMP_CXX)
