trisense_library(NAME sim_encoder
  SOURCES encoder_model.cc
  PUBLIC_DEPS trisense_sim_scenario trisense_sim_trajectory)
