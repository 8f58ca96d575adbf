trisense_library(NAME core_image_edges
  SOURCES plate_detector.cc plate_edges.cc
  PUBLIC_DEPS trisense_core_geometry trisense_core_io opencv_core
  PRIVATE_DEPS trisense_core_stats opencv_imgproc)
