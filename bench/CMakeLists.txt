# Google Benchmark executables; they land in build/bench/.
trisense_bench(NAME bench_camera SOURCES camera_bench.cc
  DEPS trisense_sim_camera trisense_sim_trajectory trisense_sim_dataset)
target_compile_definitions(bench_camera PRIVATE TRISENSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
trisense_bench(NAME bench_gpr SOURCES gpr_bench.cc DEPS trisense_sim_gpr trisense_sim_scenario)
trisense_bench(NAME bench_vo SOURCES vo_bench.cc DEPS trisense_core_vo trisense_sim_camera trisense_sim_dataset
  trisense_sim_trajectory opencv_imgproc)
target_compile_definitions(bench_vo PRIVATE TRISENSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
trisense_bench(NAME bench_fusion SOURCES fusion_bench.cc
  DEPS trisense_core_fusion trisense_sim_dataset trisense_eval_metrics trisense_eval_fusion_keys)
target_compile_definitions(bench_fusion PRIVATE TRISENSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# `make bench` prints the speed targets' ratios from the benchmarks' JSON.
add_executable(ratios ratios.cc)
target_link_libraries(ratios PRIVATE nlohmann_json::nlohmann_json)
trisense_warnings(ratios)
set_target_properties(ratios PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
trisense_bench(NAME bench_plans SOURCES plans_bench.cc
  DEPS trisense_core_plans trisense_core_fusion trisense_sim_dataset trisense_eval_plan_scores
  trisense_eval_fusion_keys opencv_core)
target_compile_definitions(bench_plans PRIVATE TRISENSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
