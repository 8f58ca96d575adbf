cmake_minimum_required(VERSION 3.25)
project(trisense VERSION 0.1.0 LANGUAGES C CXX)

# trisense: simulation-and-evaluation bench for encoder-camera-GPR tri-sensor
# mapping. One library per folder; target_link_libraries encodes the module
# rules of DESIGN.md section 1, so a layering mistake fails to link.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TRISENSE_BUILD_TESTS "Build the GTest suite" ON)
option(TRISENSE_BUILD_BENCH "Build the Google Benchmark executables" ON)
option(TRISENSE_BUILD_FUZZERS "Build the libFuzzer targets (needs clang; the fuzz preset)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(TrisenseTargets)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(embree 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)  # stella_vslam map databases (core/io/stella_map.cc)
find_package(OpenMP REQUIRED)
find_package(GDAL CONFIG REQUIRED)  # deck plans as GeoTIFFs (core/plans/geotiff.cc)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

configure_file(cmake/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/trisense_version.h @ONLY)

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(eval)

if(TRISENSE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(TRISENSE_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(TRISENSE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
