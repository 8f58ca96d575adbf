trisense_library(NAME core_scale
  SOURCES local_scale.cc
  PUBLIC_DEPS trisense_core_fusion_types)
