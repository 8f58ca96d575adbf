trisense_library(NAME core_io
  SOURCES file_util.cc csv.cc tum.cc image.cc yaml_util.cc camera_dataset.cc rig.cc dzt.cc
          content_hash.cc ply.cc stella_map.cc option_keys.cc
  PUBLIC_DEPS trisense_core_geometry yaml-cpp
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs SQLite::SQLite3)
