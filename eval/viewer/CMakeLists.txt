# The viewer's page (web/) and three.js from npm (web/package-lock.json pins
# it) are compiled into the library, so `trisense view` needs no network and
# no install path.
set(web ${CMAKE_CURRENT_BINARY_DIR}/web)
set(three ${web}/node_modules/three)
trisense_npm_ci(SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/web BINARY_DIR ${web}
  OUTPUTS ${three}/build/three.min.js ${three}/examples/js/controls/OrbitControls.js
  COMMENT "vendoring three.js for the viewer")
set(assets
  ViewerHtml=${CMAKE_CURRENT_SOURCE_DIR}/web/index.html
  ViewerJs=${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.js
  ViewerCss=${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.css
  ThreeJs=${three}/build/three.min.js
  OrbitControlsJs=${three}/examples/js/controls/OrbitControls.js)
set(asset_files)
foreach(entry IN LISTS assets)
  string(REGEX REPLACE "^[^=]*=" "" file "${entry}")
  list(APPEND asset_files ${file})
endforeach()
string(REPLACE ";" "\;" assets_arg "${assets}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cc
          -DNAMESPACE=trisense::eval "-DFILES=${assets_arg}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${asset_files} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake)
trisense_library(NAME eval_viewer
  SOURCES viewer.cc ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cc
  PUBLIC_DEPS trisense_core_io
  PRIVATE_DEPS trisense_eval_json_file trisense_eval_metrics trisense_core_gpr trisense_core_geometry trisense_core_image_edges
               trisense_sim_raster nlohmann_json::nlohmann_json yaml-cpp)
