trisense_library(NAME eval_stats
  SOURCES quantile.cc summary_json.cc
  PUBLIC_DEPS nlohmann_json::nlohmann_json trisense_core_stats
  PRIVATE_DEPS trisense_core_io)
