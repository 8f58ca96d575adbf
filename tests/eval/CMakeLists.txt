trisense_test(NAME eval/cli/errors SOURCES cli/errors_test.cc DEPS trisense_core_io LABELS integration)
trisense_test(NAME eval/cli/radargram SOURCES cli/radargram_test.cc DEPS trisense_core_io LABELS integration)
trisense_test(NAME eval/cli/run SOURCES cli/run_test.cc DEPS trisense_core_io trisense_sim_dataset nlohmann_json::nlohmann_json LABELS integration)
trisense_test(NAME eval/stats/quantile SOURCES stats/quantile_test.cc DEPS trisense_eval_stats LABELS unit)
trisense_test(NAME eval/study/study_spec SOURCES study/study_spec_test.cc DEPS trisense_eval_study LABELS unit)
trisense_test(NAME eval/study/summary SOURCES study/summary_test.cc DEPS trisense_eval_study LABELS unit)
trisense_test(NAME eval/study/montecarlo SOURCES study/montecarlo_test.cc DEPS trisense_eval_study trisense_core_io LABELS integration)
trisense_test(NAME eval/study/slurm SOURCES study/slurm_test.cc DEPS trisense_eval_study trisense_core_io LABELS integration)
trisense_test(NAME eval/study/parallel SOURCES study/parallel_test.cc DEPS trisense_eval_study trisense_core_io LABELS integration)
# The accuracy gate of CI: its verdicts (gate.md, gate-junit.xml) stay in build/gate/.
add_test(NAME eval/gate/accuracy
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gate/accuracy_gate.sh $<TARGET_FILE:trisense>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/gate)
set_tests_properties(eval/gate/accuracy PROPERTIES LABELS integration TIMEOUT 1200)
trisense_test(NAME eval/metrics/metrics SOURCES metrics/metrics_test.cc DEPS trisense_eval_metrics trisense_core_io LABELS unit)
trisense_test(NAME eval/viewer/exports SOURCES viewer/exports_test.cc DEPS trisense_core_io trisense_core_geometry trisense_sim_dataset nlohmann_json::nlohmann_json LABELS integration)
# The viewer in headless Chromium (Debian's), driven by playwright-core from
# npm (viewer/package-lock.json pins it; installed into the build tree).
set(viewer_test_npm ${CMAKE_CURRENT_BINARY_DIR}/viewer_npm)
trisense_npm_ci(SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/viewer BINARY_DIR ${viewer_test_npm}
  OUTPUTS ${viewer_test_npm}/node_modules/playwright-core/package.json
  COMMENT "playwright-core for the viewer's browser test")
add_custom_target(viewer_test_npm ALL DEPENDS ${viewer_test_npm}/node_modules/playwright-core/package.json)
add_test(NAME eval/viewer/browser
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_browser.sh $<TARGET_FILE:trisense>
                 ${PROJECT_SOURCE_DIR} ${viewer_test_npm}/node_modules ${PROJECT_BINARY_DIR}/viewer_test)
set_tests_properties(eval/viewer/browser PROPERTIES LABELS integration TIMEOUT 600)
trisense_test(NAME eval/vo_import/fusion SOURCES vo_import/import_fusion_test.cc DEPS trisense_core_vo trisense_core_io trisense_core_fusion trisense_sim_dataset nlohmann_json::nlohmann_json LABELS integration)
trisense_test(NAME eval/texture_stats/texture_stats SOURCES texture_stats/texture_stats_test.cc
  DEPS trisense_eval_texture_stats opencv_imgproc LABELS unit)
trisense_test(NAME eval/plan_scores/plans SOURCES plan_scores/plans_test.cc
  DEPS trisense_core_plans trisense_eval_plan_scores trisense_sim_dataset trisense_sim_scenario nlohmann_json::nlohmann_json LABELS integration)
trisense_test(NAME eval/results/checksums SOURCES results/checksums_test.cc
  DEPS trisense_core_io nlohmann_json::nlohmann_json LABELS integration)
