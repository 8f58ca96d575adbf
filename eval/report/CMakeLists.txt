# The report's plotting library comes from npm at build time (web/package-lock.json
# pins it) and is compiled into the library, so reports are offline.
find_program(NPM_EXECUTABLE npm REQUIRED)
set(web ${CMAKE_CURRENT_BINARY_DIR}/web)
set(uplot_dist ${web}/node_modules/uplot/dist)
add_custom_command(
  OUTPUT ${uplot_dist}/uPlot.iife.min.js ${uplot_dist}/uPlot.min.css
  COMMAND ${CMAKE_COMMAND} -E make_directory ${web}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/web/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json ${web}
  COMMAND ${NPM_EXECUTABLE} ci --prefix ${web} --no-audit --no-fund --loglevel=error
  DEPENDS web/package.json web/package-lock.json
  COMMENT "npm: vendoring uPlot for reports")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc
          -DNAMESPACE=trisense::eval
          "-DFILES=UplotJs=${uplot_dist}/uPlot.iife.min.js\;UplotCss=${uplot_dist}/uPlot.min.css"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${uplot_dist}/uPlot.iife.min.js ${uplot_dist}/uPlot.min.css
          ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake)
trisense_library(NAME eval_report
  SOURCES report.cc study_figures.cc chart.cc ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc
  PUBLIC_DEPS trisense_core_io
  PRIVATE_DEPS trisense_eval_study trisense_eval_metrics trisense_eval_stats trisense_core_gpr trisense_core_geometry
               nlohmann_json::nlohmann_json opencv_core opencv_imgproc)
