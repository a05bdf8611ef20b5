# SPDX-License-Identifier: GPL-3.0-or-later
# Fuzzing (issue 10, docs/reliability.md). One target per reader; each target's source defines
# LLVMFuzzerTestOneInput and is built in one of two ways:
#   - FUZZYNAV_FUZZ=ON (the `asan` preset, clang, whose build also holds the sanitized test suite;
#     the `fuzz` preset is the same build, fuzz targets only): a libFuzzer executable
#     fuzz_<name> (-fsanitize=fuzzer,address,undefined; the libraries get fuzzer-no-link from
#     fuzzynav_add_module), run by fuzz/run-fuzzers (`make fuzz FUZZ_SECONDS=N`);
#   - the normal builds (tests on): replay_fuzz_<name>, the same entry point with a main() that
#     replays files, and a ctest test that replays the seed corpus plus every input a fuzzer
#     ever crashed on (tests/regressions/<name>/), so a fixed crash stays fixed.
#
# fuzzynav_fuzz_target(NAME SOURCES ... LIBS ... SEEDS glob... DICT file MAX_LEN bytes)
# SEEDS are globs relative to the source tree; the files they match at configure time are the
# seed corpus (listed for fuzz/run-fuzzers in <build>/fuzz/<name>.seeds).

set(FUZZYNAV_FUZZ_TARGETS "" CACHE INTERNAL "")

add_library(fuzzynav_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(fuzzynav_fuzz_support PUBLIC fuzzynav::dsl fuzzynav::fuzzy_engine)
fuzzynav_target_flags(fuzzynav_fuzz_support)

function(fuzzynav_fuzz_target name)
  cmake_parse_arguments(ARG "" "DICT;MAX_LEN" "SOURCES;LIBS;SEEDS" ${ARGN})
  set(seed_files "")
  foreach(glob IN LISTS ARG_SEEDS)
    file(GLOB matched CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${glob})
    list(APPEND seed_files ${matched})
  endforeach()
  list(SORT seed_files)
  set(regressions ${PROJECT_SOURCE_DIR}/tests/regressions/${name})
  if(FUZZYNAV_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} ${ARG_SOURCES})
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    string(REPLACE ";" "\n" seed_lines "${seed_files}")
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${name}.seeds "${seed_lines}\n")
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${name}.options
         "dict=${CMAKE_CURRENT_SOURCE_DIR}/${ARG_DICT}\nmax_len=${ARG_MAX_LEN}\nregressions=${regressions}\n")
    set(FUZZYNAV_FUZZ_TARGETS ${FUZZYNAV_FUZZ_TARGETS} ${name} CACHE INTERNAL "")
  else()
    if(NOT FUZZYNAV_REPLAYS)
      return()
    endif()
    set(target replay_fuzz_${name})
    add_executable(${target} ${ARG_SOURCES} replay_main.cpp)
    add_test(NAME "regressions: ${name}: the seed corpus and every crash input found replay cleanly"
             COMMAND ${target} ${regressions} ${seed_files})
  endif()
  target_link_libraries(${target} PRIVATE fuzzynav_fuzz_support ${ARG_LIBS})
  target_compile_definitions(${target} PRIVATE FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  fuzzynav_target_flags(${target})
endfunction()

fuzzynav_fuzz_target(fll SOURCES fuzz_fll.cpp DICT dict/fll.dict MAX_LEN 16384
  SEEDS rulebases/*.fll tests/dsl/data/valid/*.fll tests/dsl/data/errors/*.fll tests/cli/data/*.fll)
fuzzynav_fuzz_target(rule SOURCES fuzz_rule.cpp DICT dict/rule.dict MAX_LEN 1024
  SEEDS fuzz/seeds/rule/*)
fuzzynav_fuzz_target(json_rulebase SOURCES fuzz_json_rulebase.cpp DICT dict/json_rulebase.dict MAX_LEN 16384
  SEEDS rulebases/*.json fuzz/seeds/json_rulebase/* tests/dsl/data/errors/*.json tests/dsl/data/valid/*.json)
fuzzynav_fuzz_target(fis SOURCES fuzz_fis.cpp DICT dict/fis.dict MAX_LEN 16384
  SEEDS fuzz/seeds/fis/* tests/dsl/data/fis/*.fis tests/dsl/data/errors/*.fis)
fuzzynav_fuzz_target(fcl SOURCES fuzz_fcl.cpp DICT dict/fcl.dict MAX_LEN 16384
  SEEDS fuzz/seeds/fcl/* tests/dsl/data/fcl/*.fcl tests/dsl/data/errors/*.fcl tests/corpus/fcl/*.fcl)
fuzzynav_fuzz_target(scenario SOURCES fuzz_scenario.cpp DICT dict/scenario.dict MAX_LEN 16384
  LIBS fuzzynav::sim
  SEEDS scenarios/*.json tests/sim/data/*.json)
fuzzynav_fuzz_target(vehicle SOURCES fuzz_vehicle.cpp DICT dict/vehicle.dict MAX_LEN 8192
  LIBS fuzzynav::vehicle
  SEEDS scenarios/vehicles/*.json tests/vehicle/data/*.json)
fuzzynav_fuzz_target(eval_csv DICT dict/eval_csv.dict MAX_LEN 4096
  SOURCES fuzz_eval_csv.cpp ${PROJECT_SOURCE_DIR}/apps/command.cpp ${PROJECT_SOURCE_DIR}/apps/cli_options.cpp
  LIBS CLI11::CLI11 nlohmann_json::nlohmann_json PkgConfig::FUZZYLITE fuzzynav::experiment
  SEEDS fuzz/seeds/eval_csv/* rulebases/*.csv)
fuzzynav_fuzz_target(sweep_option SOURCES fuzz_sweep_option.cpp DICT dict/sweep_option.dict MAX_LEN 2048
  LIBS fuzzynav::experiment
  SEEDS fuzz/seeds/sweep_option/*)
fuzzynav_fuzz_target(suite SOURCES fuzz_suite.cpp DICT dict/suite.dict MAX_LEN 16384
  LIBS fuzzynav::sim
  SEEDS scenarios/suites/*.json)
fuzzynav_fuzz_target(navigator SOURCES fuzz_navigator.cpp DICT dict/navigator.dict MAX_LEN 16384
  LIBS fuzzynav::nav fuzzynav::dsl
  SEEDS scenarios/navigators/*.json tests/nav/data/errors/*.json)

fuzzynav_fuzz_target(tune_data SOURCES fuzz_tune_data.cpp DICT dict/tune_data.dict MAX_LEN 4096
  LIBS fuzzynav::tune
  SEEDS tests/tune/data/errors/*.csv fuzz/seeds/eval_csv/* rulebases/*.csv)
fuzzynav_fuzz_target(tune_history SOURCES fuzz_tune_history.cpp DICT dict/tune_history.dict MAX_LEN 4096
  LIBS fuzzynav::tune
  SEEDS fuzz/seeds/tune_history/*)

if(FUZZYNAV_FUZZ)
  set(fuzz_executables "")
  foreach(name IN LISTS FUZZYNAV_FUZZ_TARGETS)
    list(APPEND fuzz_executables fuzz_${name})
  endforeach()
  add_custom_target(fuzz_targets DEPENDS ${fuzz_executables})
  string(REPLACE ";" "\n" target_lines "${FUZZYNAV_FUZZ_TARGETS}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets "${target_lines}\n")
endif()
