trisense_library(NAME core_plans
  SOURCES plan_frame.cc height_field.cc orthomosaic.cc gpr_plan.cc geotiff.cc plans.cc
  PUBLIC_DEPS trisense_core_io trisense_core_geometry trisense_core_gpr trisense_core_fusion
  PRIVATE_DEPS trisense_core_stats GDAL::GDAL nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc)
