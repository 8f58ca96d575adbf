# Google Benchmark executables; they land in build/bench/.
trisense_bench(NAME bench_camera SOURCES camera_bench.cc
  DEPS trisense_sim_camera trisense_sim_trajectory)
trisense_bench(NAME bench_gpr SOURCES gpr_bench.cc DEPS trisense_sim_gpr trisense_sim_scenario)
