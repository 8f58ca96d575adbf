trisense_library(NAME core_scale
  SOURCES local_scale.cc
  PUBLIC_DEPS trisense_core_correspondence trisense_core_virtual_poses)
