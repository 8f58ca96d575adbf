trisense_library(NAME core_virtual_poses SOURCES virtual_poses.cc PUBLIC_DEPS
                     trisense_core_fusion_types trisense_core_image_edges trisense_core_geometry)
