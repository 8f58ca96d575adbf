trisense_library(NAME eval_metrics
  SOURCES metrics.cc map_metrics.cc
  PUBLIC_DEPS trisense_core_io trisense_core_geometry nlohmann_json::nlohmann_json
  PRIVATE_DEPS trisense_eval_json_file trisense_eval_stats trisense_sim_surface yaml-cpp)
