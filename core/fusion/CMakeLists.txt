trisense_library(NAME core_fusion
  SOURCES fusion_options.cc pipeline.cc
  PUBLIC_DEPS trisense_core_vo trisense_core_io
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
