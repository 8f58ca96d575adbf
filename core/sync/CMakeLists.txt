trisense_library(NAME core_sync
  SOURCES sync.cc
  PUBLIC_DEPS trisense_core_fusion_types)
