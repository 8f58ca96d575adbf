trisense_library(NAME core_geometry
  SOURCES rigid3.cc camera_model.cc triangulation.cc alignment.cc
  PUBLIC_DEPS Eigen3::Eigen)
