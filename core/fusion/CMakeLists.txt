trisense_library(NAME core_fusion
  SOURCES fusion_options.cc fusion_run.cc fused_outputs.cc map_export.cc pipeline.cc stages.cc
          uncertainty.cc vo_stage.cc gpr_events_stage.cc image_edges_stage.cc correspondence_stage.cc
          scale_stage.cc optimize_stage.cc georef_stage.cc plausibility_stage.cc
  PUBLIC_DEPS trisense_core_vo trisense_core_io trisense_core_optimize trisense_core_gpr
    trisense_core_gpr_events trisense_core_image_edges
  PRIVATE_DEPS trisense_core_virtual_poses trisense_core_correspondence
    trisense_core_scale trisense_core_sync trisense_core_georef nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc)
