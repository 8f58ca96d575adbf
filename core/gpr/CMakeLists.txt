trisense_library(NAME core_gpr
  SOURCES processing.cc radargram_image.cc display_chain.cc
  PUBLIC_DEPS trisense_core_io
  PRIVATE_DEPS opencv_core opencv_imgproc)
