trisense_test(NAME sim/scenario/scenario SOURCES scenario/scenario_test.cc DEPS trisense_sim_scenario LABELS unit)
trisense_test(NAME sim/trajectory/cart_path SOURCES trajectory/cart_path_test.cc
  DEPS trisense_sim_trajectory trisense_sim_scenario LABELS unit)
trisense_test(NAME sim/camera/renderer SOURCES camera/renderer_test.cc
  DEPS trisense_sim_camera trisense_sim_trajectory trisense_sim_dataset opencv_core opencv_imgproc LABELS unit)
trisense_test(NAME sim/raster/osmesa_cross_check SOURCES raster/osmesa_cross_check_test.cc
  DEPS trisense_sim_raster trisense_sim_camera trisense_sim_trajectory trisense_sim_dataset opencv_core opencv_imgproc
  LABELS integration)
trisense_test(NAME sim/dataset/camera_dataset SOURCES dataset/camera_dataset_test.cc
  DEPS trisense_sim_dataset trisense_sim_camera trisense_sim_scenario trisense_core_io opencv_core opencv_imgproc opencv_imgcodecs
  opencv_features2d LABELS integration)
trisense_test(NAME sim/gpr/gprmax_reference SOURCES gpr/gprmax_reference_test.cc
  DEPS trisense_sim_gpr nlohmann_json::nlohmann_json LABELS unit)
trisense_test(NAME sim/dataset/tssm_truth SOURCES dataset/tssm_truth_test.cc
  DEPS trisense_sim_dataset trisense_sim_encoder trisense_sim_trajectory trisense_sim_world LABELS unit)
trisense_test(NAME sim/dataset/wheel_calibration SOURCES dataset/wheel_calibration_test.cc
  DEPS trisense_sim_dataset trisense_sim_encoder trisense_sim_trajectory trisense_sim_world LABELS integration)
trisense_test(NAME sim/encoder/encoder_model SOURCES encoder/encoder_model_test.cc DEPS trisense_sim_encoder LABELS unit)
trisense_test(NAME sim/gpr/gpr_model SOURCES gpr/gpr_model_test.cc DEPS trisense_sim_gpr LABELS unit)
trisense_test(NAME sim/dataset/gpr_dataset SOURCES dataset/gpr_dataset_test.cc
  DEPS trisense_sim_dataset trisense_core_io trisense_core_gpr nlohmann_json::nlohmann_json LABELS integration)
trisense_test(NAME sim/world/deck_texture SOURCES world/deck_texture_test.cc DEPS trisense_sim_world LABELS unit)
trisense_test(NAME sim/camera/camera_effects SOURCES camera/camera_effects_test.cc
  DEPS trisense_sim_camera trisense_sim_dataset LABELS unit)
trisense_test(NAME sim/surface/deck_surface SOURCES surface/deck_surface_test.cc
  DEPS trisense_sim_surface trisense_sim_trajectory trisense_sim_world trisense_sim_dataset trisense_core_io LABELS unit)
trisense_test(NAME sim/dataset/camera_calibration SOURCES dataset/camera_calibration_test.cc
  DEPS trisense_sim_dataset trisense_core_io LABELS unit)
