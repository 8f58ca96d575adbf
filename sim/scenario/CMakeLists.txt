set(builtin ${PROJECT_SOURCE_DIR}/scenarios/paper_bridge.yaml)
file(READ ${builtin} TRISENSE_BUILTIN_SCENARIO)
configure_file(builtin_scenario.cc.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenario.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${builtin})
trisense_library(NAME sim_scenario
  SOURCES scenario.cc scenario_keys.cc ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenario.cc
  PUBLIC_DEPS trisense_core_io
  PRIVATE_DEPS yaml-cpp)
