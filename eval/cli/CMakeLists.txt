trisense_library(NAME eval_cli
  SOURCES commands.cc progress.cc study_commands.cc
  PUBLIC_DEPS trisense_core_io trisense_core_gpr trisense_core_fusion
  PRIVATE_DEPS trisense_eval_metrics trisense_eval_study trisense_eval_report trisense_eval_viewer trisense_sim_dataset trisense_sim_scenario nlohmann_json::nlohmann_json)
add_executable(trisense main.cc)
target_link_libraries(trisense PRIVATE trisense_eval_cli CLI11::CLI11)
trisense_warnings(trisense)
set_target_properties(trisense PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
