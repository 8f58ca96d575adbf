trisense_library(NAME core_optimize
  SOURCES fusion_costs.cc fusion_optimizer.cc
  PUBLIC_DEPS trisense_core_sync trisense_core_fusion_types trisense_core_vo Ceres::ceres)
