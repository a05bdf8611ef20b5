# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.22)
project(fuzzynav VERSION 0.1.0 DESCRIPTION "Data-driven fuzzy-logic robot navigation" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FUZZYNAV_BUILD_TESTS "Build the Catch2 test executables" ON)
option(FUZZYNAV_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(FUZZYNAV_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(FUZZYNAV_FUZZ "Build the libFuzzer targets of fuzz/ (clang; the fuzz preset)" OFF)
# The replay tests of fuzz/ (regressions: NAME). Off in the asan preset: the fuzz build (clang,
# ASan + UBSan) replays the same seed and regression inputs first whenever it runs (make fuzz,
# .ci/run), and the asan build saves their 20 translation units.
option(FUZZYNAV_REPLAYS "Build the fuzz targets' replay tests in the normal builds" ON)

find_program(FUZZYNAV_CCACHE ccache)
if(FUZZYNAV_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${FUZZYNAV_CCACHE}")
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")

include(GNUInstallDirs)
include(cmake/FuzzynavDependencies.cmake)
include(cmake/FuzzynavModule.cmake)

# Modules, in their order of use (a module links only the ones before it; docs/architecture.md).
add_subdirectory(common)
add_subdirectory(fuzzy_engine)
add_subdirectory(dsl)
add_subdirectory(export_c)
add_subdirectory(vehicle)
add_subdirectory(control)
add_subdirectory(nav)
add_subdirectory(sim)
add_subdirectory(report)
add_subdirectory(experiment)
add_subdirectory(tune)

add_library(fuzzynav INTERFACE)
add_library(fuzzynav::fuzzynav ALIAS fuzzynav)
target_link_libraries(fuzzynav INTERFACE
  fuzzynav_common fuzzynav_dsl fuzzynav_export_c fuzzynav_fuzzy_engine fuzzynav_vehicle fuzzynav_control fuzzynav_nav fuzzynav_sim fuzzynav_report fuzzynav_experiment fuzzynav_tune)
set_target_properties(fuzzynav PROPERTIES EXPORT_NAME fuzzynav)
install(TARGETS fuzzynav EXPORT fuzzynavTargets)

add_subdirectory(apps)

if(FUZZYNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# fuzz/: libFuzzer targets (FUZZYNAV_FUZZ) or, in the normal builds, their replay tests.
if(FUZZYNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FUZZYNAV_FUZZ needs clang (libFuzzer): use `cmake --preset asan` or `--preset fuzz`")
  endif()
  add_subdirectory(fuzz)
elseif(FUZZYNAV_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
if(FUZZYNAV_BUILD_BENCH AND benchmark_FOUND)
  add_subdirectory(bench)
endif()

include(cmake/FuzzynavInstall.cmake)
