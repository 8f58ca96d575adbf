trisense_library(NAME core_geometry
  SOURCES rigid3.cc camera_model.cc triangulation.cc alignment.cc principal_axes.cc
  PUBLIC_DEPS Eigen3::Eigen)
