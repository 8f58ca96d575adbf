trisense_library(NAME eval_stats
  SOURCES quantile.cc
  PRIVATE_DEPS trisense_core_io)
