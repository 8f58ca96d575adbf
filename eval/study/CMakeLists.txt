trisense_library(NAME eval_study
  SOURCES ablation.cc
  PUBLIC_DEPS trisense_sim_scenario trisense_core_io
  PRIVATE_DEPS trisense_eval_metrics trisense_sim_dataset trisense_core_fusion nlohmann_json::nlohmann_json opencv_core)
