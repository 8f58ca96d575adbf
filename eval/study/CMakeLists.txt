trisense_library(NAME eval_study
  SOURCES ablation.cc study_spec.cc trial_log.cc process_pool.cc summary.cc montecarlo.cc merge.cc
          gate.cc
  PUBLIC_DEPS trisense_sim_scenario trisense_core_io nlohmann_json::nlohmann_json
  PRIVATE_DEPS trisense_eval_json_file trisense_eval_fusion_keys trisense_eval_metrics trisense_eval_stats trisense_sim_dataset trisense_core_fusion opencv_core)
