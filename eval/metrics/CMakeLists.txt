trisense_library(NAME eval_metrics
  SOURCES metrics.cc
  PUBLIC_DEPS trisense_core_io nlohmann_json::nlohmann_json
  PRIVATE_DEPS trisense_core_geometry trisense_eval_stats)
