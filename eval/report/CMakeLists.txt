# The report's plotting library comes from npm at build time (web/package-lock.json
# pins it) and is compiled into the library, so reports are offline.
set(web ${CMAKE_CURRENT_BINARY_DIR}/web)
set(uplot_dist ${web}/node_modules/uplot/dist)
trisense_npm_ci(SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/web BINARY_DIR ${web}
  OUTPUTS ${uplot_dist}/uPlot.iife.min.js ${uplot_dist}/uPlot.min.css
  COMMENT "vendoring uPlot for reports")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc
          -DNAMESPACE=trisense::eval
          "-DFILES=UplotJs=${uplot_dist}/uPlot.iife.min.js\;UplotCss=${uplot_dist}/uPlot.min.css"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${uplot_dist}/uPlot.iife.min.js ${uplot_dist}/uPlot.min.css
          ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake)
trisense_library(NAME eval_report
  SOURCES report.cc study_figures.cc chart.cc plan_section.cc ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc
  PUBLIC_DEPS trisense_core_io
  PRIVATE_DEPS trisense_eval_json_file trisense_eval_plan_scores trisense_eval_study trisense_eval_metrics trisense_eval_stats trisense_core_gpr trisense_core_geometry
               nlohmann_json::nlohmann_json opencv_core opencv_imgproc)
