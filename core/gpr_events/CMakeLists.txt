trisense_library(NAME core_gpr_events
  SOURCES gpr_events.cc
  PUBLIC_DEPS trisense_core_io
  PRIVATE_DEPS trisense_core_stats trisense_core_gpr)
