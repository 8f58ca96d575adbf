# Helpers that give every trisense target the same flags and layout.

# Warnings are errors on our own code only; dependencies come in as SYSTEM
# includes through their imported targets.
# -Wno-restrict: GCC 12 reports false positives on std::string concatenation
# (GCC bug 105329).
function(trisense_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endfunction()

# trisense_library(NAME core_io SOURCES a.cc b.cc PUBLIC_DEPS ... PRIVATE_DEPS ...)
# declares the library trisense_NAME; include paths are rooted at the repo.
function(trisense_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(trisense_${ARG_NAME} STATIC ${ARG_SOURCES})
  target_include_directories(trisense_${ARG_NAME} PUBLIC ${PROJECT_SOURCE_DIR}
                             ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(trisense_${ARG_NAME} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  trisense_warnings(trisense_${ARG_NAME})
endfunction()

# trisense_test(NAME core/io/dzt SOURCES dzt_test.cc DEPS ... LABELS unit [TIMEOUT s])
# builds one GTest executable and registers it with ctest under NAME.
function(trisense_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  string(REPLACE "/" "_" exe ${ARG_NAME})
  add_executable(test_${exe} ${ARG_SOURCES})
  target_link_libraries(test_${exe} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${exe} PRIVATE
      TRISENSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      TRISENSE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
      TRISENSE_CLI="$<TARGET_FILE:trisense>")
  trisense_warnings(test_${exe})
  add_test(NAME ${ARG_NAME} COMMAND test_${exe})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  set_tests_properties(${ARG_NAME} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
  if("unit" IN_LIST ARG_LABELS)
    set_property(GLOBAL APPEND PROPERTY TRISENSE_UNIT_TESTS test_${exe})
  endif()
endfunction()

# trisense_bench(NAME bench_camera SOURCES camera_bench.cc DEPS ...)
function(trisense_bench)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  trisense_warnings(${ARG_NAME})
  set_target_properties(${ARG_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()

# Installs the npm packages that SOURCE_DIR/package-lock.json pins into
# BINARY_DIR/node_modules at build time (`npm ci`), for the OUTPUTS other
# rules depend on (files under BINARY_DIR/node_modules).
# trisense_npm_ci(SOURCE_DIR web BINARY_DIR ${dir} OUTPUTS a.js b.css COMMENT "...")
find_program(NPM_EXECUTABLE npm REQUIRED)
function(trisense_npm_ci)
  cmake_parse_arguments(ARG "" "SOURCE_DIR;BINARY_DIR;COMMENT" "OUTPUTS" ${ARGN})
  add_custom_command(
    OUTPUT ${ARG_OUTPUTS}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${ARG_BINARY_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy ${ARG_SOURCE_DIR}/package.json ${ARG_SOURCE_DIR}/package-lock.json
            ${ARG_BINARY_DIR}
    COMMAND ${NPM_EXECUTABLE} ci --prefix ${ARG_BINARY_DIR} --no-audit --no-fund --loglevel=error
    DEPENDS ${ARG_SOURCE_DIR}/package.json ${ARG_SOURCE_DIR}/package-lock.json
    COMMENT "npm: ${ARG_COMMENT}")
endfunction()
