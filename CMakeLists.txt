cmake_minimum_required(VERSION 3.25)
project(jig VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(DEFINED ENV{CI})
  set(_jig_werror_default ON)
else()
  set(_jig_werror_default OFF)
endif()
option(JIG_WERROR "Treat warnings as errors in the project's own targets" ${_jig_werror_default})
option(JIG_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(JIG_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(JIG_FUZZ "Build the libFuzzer targets tests/<module>/fuzz (clang; scripts/fuzz)" OFF)
option(JIG_TSAN "Build with -fsanitize=thread (the tsan preset: only the threaded tests)" OFF)

if(JIG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(JIG_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(JigTarget)
if(JIG_FUZZ)
  include(JigFuzz)
endif()

# Where ../shared/datasets lives; tests skip with a message when it is absent.
set(JIG_SHARED_DATASETS "${CMAKE_CURRENT_SOURCE_DIR}/../shared/datasets" CACHE PATH "Real public datasets (read in place)")
set(JIG_DATASETS "${CMAKE_CURRENT_SOURCE_DIR}/datasets")

find_package(CGAL REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d highgui video videoio aruco)
find_package(Boost REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
if(JIG_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
find_library(LIBSVM_LIBRARY NAMES svm REQUIRED)
find_path(LIBSVM_INCLUDE_DIR NAMES svm.h PATH_SUFFIXES libsvm REQUIRED)
add_library(libsvm::svm UNKNOWN IMPORTED)
set_target_properties(libsvm::svm PROPERTIES IMPORTED_LOCATION ${LIBSVM_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${LIBSVM_INCLUDE_DIR})

# Modules, bottom up (arrows point down only):
#   core <- geometry <- grasp; core, geometry <- pair; core, geometry, draw <- physics; core <- draw; core, geometry <- corpus (tests, bench, `jig bench`);
#   core <- calib <- vision (-> geometry); core, draw <- arm; everything <- app.
set(JIG_ALL_MODULES "core;geometry;draw;corpus;grasp;pair;physics;calib;vision;arm")
set(JIG_MODULES "${JIG_ALL_MODULES}" CACHE STRING "Modules to build (for partial builds while developing)")
# A build folder configured before `pair` or `physics` existed keeps its cached list: bring the old default up to date.
if(JIG_MODULES STREQUAL "core;geometry;draw;corpus;grasp;calib;vision;arm"
   OR JIG_MODULES STREQUAL "core;geometry;draw;corpus;grasp;pair;calib;vision;arm")
  set(JIG_MODULES "${JIG_ALL_MODULES}" CACHE STRING "Modules to build (for partial builds while developing)" FORCE)
endif()
foreach(module ${JIG_MODULES} app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# ROS 1 (optional): ros/ (the jig_ros node) only when Debian's roscpp, the message packages and
# gencpp/genpy are found (cmake/JigRos.cmake); nothing else needs ROS. Not in the sanitizer and
# fuzz builds: CI runs the node once, in scripts/ros-test, on the Release build.
option(JIG_ROS "Build ros/ (jig_ros) when ROS 1 is found" ON)
if(JIG_ROS AND NOT JIG_SANITIZE AND NOT JIG_TSAN AND NOT JIG_FUZZ)
  include(JigRos)
  if(JIG_ROS_FOUND)
    add_subdirectory(ros)
  endif()
endif()

enable_testing()
add_subdirectory(tests)
if(JIG_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# Installation: libraries, headers, `jig`, share/jig, jig:: targets and jig.pc (cmake/JigInstall.cmake).
include(JigInstall)
