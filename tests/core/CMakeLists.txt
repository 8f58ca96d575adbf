trisense_test(NAME core/io/csv SOURCES io/csv_test.cc DEPS trisense_core_io LABELS unit)
trisense_test(NAME core/io/tum SOURCES io/tum_test.cc DEPS trisense_core_io LABELS unit)
trisense_test(NAME core/io/ply SOURCES io/ply_test.cc DEPS trisense_core_io LABELS unit)
trisense_test(NAME core/io/file_util SOURCES io/file_util_test.cc DEPS trisense_core_io LABELS unit)
trisense_test(NAME core/io/camera_dataset SOURCES io/camera_dataset_test.cc DEPS trisense_core_io LABELS unit)
trisense_test(NAME core/io/yaml_util SOURCES io/yaml_util_test.cc DEPS trisense_core_io LABELS unit)
trisense_test(NAME core/io/rig SOURCES io/rig_test.cc DEPS trisense_core_io LABELS unit)
trisense_test(NAME core/io/option_keys SOURCES io/option_keys_test.cc DEPS trisense_core_io LABELS unit)
trisense_test(NAME core/io/content_hash SOURCES io/content_hash_test.cc DEPS trisense_core_io LABELS unit)
trisense_test(NAME core/geometry/camera_model SOURCES geometry/camera_model_test.cc DEPS trisense_core_geometry LABELS unit)
trisense_test(NAME core/geometry/rigid3 SOURCES geometry/rigid3_test.cc DEPS trisense_core_geometry LABELS unit)
trisense_test(NAME core/geometry/principal_axes SOURCES geometry/principal_axes_test.cc DEPS trisense_core_geometry LABELS unit)
trisense_test(NAME core/io/dzt SOURCES io/dzt_test.cc DEPS trisense_core_io LABELS unit)
trisense_test(NAME core/gpr/processing SOURCES gpr/processing_test.cc DEPS trisense_core_gpr LABELS unit)
trisense_test(NAME core/geometry/triangulation_alignment SOURCES geometry/triangulation_alignment_test.cc
  DEPS trisense_core_geometry LABELS unit)
trisense_test(NAME core/vo/two_view SOURCES vo/two_view_test.cc DEPS trisense_core_vo LABELS unit)
trisense_test(NAME core/vo/pose SOURCES vo/pose_test.cc DEPS trisense_core_vo LABELS unit)
trisense_test(NAME core/vo/rolling_shutter SOURCES vo/rolling_shutter_test.cc DEPS trisense_core_vo LABELS unit)
trisense_test(NAME core/vo/reprojection_error SOURCES vo/reprojection_error_test.cc DEPS trisense_core_vo LABELS unit)
trisense_test(NAME core/vo/features SOURCES vo/features_test.cc DEPS trisense_core_vo opencv_imgproc LABELS unit)
trisense_test(NAME core/vo/vo_dataset SOURCES vo/vo_dataset_test.cc
  DEPS trisense_core_vo opencv_imgcodecs opencv_imgproc LABELS unit)
trisense_test(NAME core/vo/visual_odometry SOURCES vo/visual_odometry_test.cc
  DEPS trisense_core_vo trisense_core_image_edges trisense_sim_dataset LABELS integration)
trisense_test(NAME core/vo/accuracy SOURCES vo/vo_accuracy_test.cc
  DEPS trisense_core_vo trisense_core_image_edges trisense_sim_dataset LABELS slow TIMEOUT 3600)
trisense_test(NAME core/stats/order_statistics SOURCES stats/order_statistics_test.cc
  DEPS trisense_core_stats LABELS unit)
trisense_test(NAME core/fusion_types/fusion_types SOURCES fusion_types/fusion_types_test.cc
  DEPS trisense_core_fusion_types LABELS unit)
trisense_test(NAME core/virtual_poses/virtual_poses SOURCES virtual_poses/virtual_poses_test.cc
  DEPS trisense_core_virtual_poses LABELS unit)
trisense_test(NAME core/scale/local_scale SOURCES scale/local_scale_test.cc DEPS trisense_core_scale LABELS unit)
trisense_test(NAME core/sync/sync SOURCES sync/sync_test.cc DEPS trisense_core_sync LABELS unit)
trisense_test(NAME core/correspondence/correspondence SOURCES correspondence/correspondence_test.cc
  DEPS trisense_core_correspondence LABELS unit)
trisense_test(NAME core/optimize/fusion_costs SOURCES optimize/fusion_costs_test.cc DEPS trisense_core_optimize LABELS unit)
trisense_test(NAME core/optimize/fusion_optimizer SOURCES optimize/fusion_optimizer_test.cc
  DEPS trisense_core_optimize LABELS unit)
trisense_test(NAME core/gpr_events/gpr_events SOURCES gpr_events/gpr_events_test.cc
  DEPS trisense_core_gpr_events trisense_core_io trisense_sim_dataset LABELS integration)
trisense_test(NAME core/image_edges/image_edges SOURCES image_edges/image_edges_test.cc
  DEPS trisense_core_image_edges trisense_core_io trisense_sim_dataset yaml-cpp opencv_imgcodecs LABELS integration)
trisense_test(NAME core/georef/georef SOURCES georef/georef_test.cc DEPS trisense_core_georef LABELS unit)
trisense_test(NAME core/fusion/fusion_options SOURCES fusion/fusion_options_test.cc DEPS trisense_core_fusion LABELS unit)
trisense_test(NAME core/fusion/plausibility SOURCES fusion/plausibility_test.cc DEPS trisense_core_fusion LABELS unit)
trisense_test(NAME core/fusion/plate_scale SOURCES fusion/plate_scale_test.cc DEPS trisense_core_fusion LABELS unit)
trisense_test(NAME core/fusion/stages SOURCES fusion/stages_test.cc
  DEPS trisense_core_fusion trisense_core_io trisense_sim_dataset nlohmann_json::nlohmann_json LABELS integration)
trisense_test(NAME core/vo/vo_import SOURCES vo/vo_import_test.cc DEPS trisense_core_vo SQLite::SQLite3 LABELS unit)
trisense_test(NAME core/plans/height_field SOURCES plans/height_field_test.cc DEPS trisense_core_plans LABELS unit)
trisense_test(NAME core/plans/geotiff SOURCES plans/geotiff_test.cc DEPS trisense_core_plans GDAL::GDAL LABELS unit)
trisense_test(NAME core/plans/gpr_plan SOURCES plans/gpr_plan_test.cc
  DEPS trisense_core_plans trisense_sim_gpr trisense_sim_scenario trisense_sim_world LABELS unit)
