trisense_library(NAME core_correspondence
  SOURCES correspondence.cc
  PUBLIC_DEPS trisense_core_gpr_events trisense_core_fusion_types)
