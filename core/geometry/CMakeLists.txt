trisense_library(NAME core_geometry
  SOURCES rigid3.cc camera_model.cc
  PUBLIC_DEPS Eigen3::Eigen)
