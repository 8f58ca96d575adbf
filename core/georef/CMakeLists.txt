trisense_library(NAME core_georef
  SOURCES georef.cc
  PUBLIC_DEPS trisense_core_sync trisense_core_fusion_types)
