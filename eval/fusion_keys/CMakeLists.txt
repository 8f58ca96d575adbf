trisense_library(NAME eval_fusion_keys
  SOURCES fusion_keys.cc
  PUBLIC_DEPS trisense_sim_scenario trisense_core_fusion)
