trisense_library(NAME core_vo
  SOURCES features.cc map.cc reprojection_error.cc pose_optimizer.cc bundle_adjustment.cc two_view.cc projection_matching.cc
          local_mapping.cc relocalization.cc visual_odometry.cc vo_dataset.cc vo_import.cc
          pose_triangulation.cc lens_refinement.cc rolling_shutter.cc
  PUBLIC_DEPS trisense_core_geometry trisense_core_io opencv_core Ceres::ceres
  PRIVATE_DEPS trisense_core_stats opencv_features2d opencv_calib3d opencv_imgcodecs opencv_imgproc)
