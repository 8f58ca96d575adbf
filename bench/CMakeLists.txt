# Google Benchmark executables; they land in build/bench/.
trisense_bench(NAME bench_camera SOURCES camera_bench.cc
  DEPS trisense_sim_camera trisense_sim_trajectory trisense_sim_dataset)
trisense_bench(NAME bench_gpr SOURCES gpr_bench.cc DEPS trisense_sim_gpr trisense_sim_scenario)
trisense_bench(NAME bench_vo SOURCES vo_bench.cc DEPS trisense_core_vo trisense_sim_camera trisense_sim_dataset
  trisense_sim_trajectory opencv_imgproc)
target_compile_definitions(bench_vo PRIVATE TRISENSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
