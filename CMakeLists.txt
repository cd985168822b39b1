cmake_minimum_required(VERSION 3.16)
project(pccbf VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PCCBF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PCCBF_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# Sanitizers for every target, e.g. -DPCCBF_SANITIZE=address,undefined (scripts/sanitize runs
# the suite so); a sanitizer's report ends the program instead of being printed and passed over.
set(PCCBF_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target (empty: none)")
# The libFuzzer targets of tests/fuzz/ (scripts/fuzz), with clang only.
option(PCCBF_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)

if(PCCBF_SANITIZE)
  add_compile_options(-fsanitize=${PCCBF_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${PCCBF_SANITIZE})
endif()
if(PCCBF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PCCBF_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage feedback in every library; each fuzz target links libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/PccbfLibrary.cmake)

# One static library per top-level folder. The link lines encode DESIGN.md's one-way arrows:
# cli -> analysis -> render -> pipeline, cli -> samples -> replay, render, pipeline,
# analysis -> replay, replay -> the pipeline's input types (header-only) and common.
pccbf_library(common DEPS yaml-cpp fmt::fmt nlohmann_json::nlohmann_json PNG::PNG PkgConfig::TURBOJPEG)
pccbf_library(pipeline DEPS pccbf_common Eigen3::Eigen opencv_core opencv_imgproc opencv_dnn ${PCL_LIBRARIES}
  nanoflann::nanoflann PkgConfig::IPOPT LAPACK::LAPACK)
pccbf_library(replay DEPS pccbf_common rosbag_storage_plain PkgConfig::LZ4 PkgConfig::XXHASH BZip2::BZip2 Eigen3::Eigen)
pccbf_library(render DEPS pccbf_pipeline OpenGL::OpenGL OpenGL::EGL opencv_core opencv_imgproc
  opencv_freetype)
pccbf_library(analysis DEPS pccbf_replay pccbf_render pccbf_pipeline nlohmann_json::nlohmann_json)
# The closed loop drives the replay run's session (DESIGN.md §1: cli -> samples -> analysis).
pccbf_library(samples DEPS pccbf_analysis pccbf_replay pccbf_render pccbf_pipeline opencv_calib3d)

file(GLOB PCCBF_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.cpp)
add_executable(pccbf ${PCCBF_CLI_SOURCES})
target_link_libraries(pccbf PRIVATE pccbf_analysis pccbf_samples CLI11::CLI11
  nlohmann_json::nlohmann_json)
pccbf_warnings(pccbf)

# The data that ships with pccbf (common/data_dir.hpp): under share/pccbf/ of the build tree,
# where build/pccbf and the test programs find it, and of the install prefix.
# Each entry is SOURCE=SHARE_PATH: the source file and its path under share/pccbf/.
set(PCCBF_SHIPPED_FILES
  models/fastestdet/FastestDet.onnx=models/fastestdet/FastestDet.onnx
  models/fastestdet/coco.names=models/fastestdet/coco.names
  models/fastestdet/LICENSE.md=models/fastestdet/LICENSE.md
  third_party/uplot/uPlot.iife.min.js=uplot/uPlot.iife.min.js
  third_party/uplot/uPlot.min.css=uplot/uPlot.min.css
  third_party/uplot/LICENSE=uplot/LICENSE)
foreach(entry ${PCCBF_SHIPPED_FILES})
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 source)
  list(GET parts 1 target)
  configure_file(${PROJECT_SOURCE_DIR}/${source} ${PROJECT_BINARY_DIR}/share/pccbf/${target} COPYONLY)
  get_filename_component(folder ${target} DIRECTORY)
  install(FILES ${source} DESTINATION ${CMAKE_INSTALL_DATADIR}/pccbf/${folder})
endforeach()
install(TARGETS pccbf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
include(cmake/Package.cmake)

if(PCCBF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PCCBF_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(PCCBF_BUILD_BENCHMARKS AND benchmark_FOUND)
  add_subdirectory(benchmarks)
endif()
