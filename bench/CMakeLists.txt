# SPDX-License-Identifier: GPL-3.0-or-later
# Each bench/bench_*.cpp is a Google Benchmark program, built to build/bin/bench_*.
file(GLOB FUZZYNAV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${FUZZYNAV_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE fuzzynav::fuzzynav benchmark::benchmark PkgConfig::FUZZYLITE)
  target_compile_definitions(${name} PRIVATE FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  fuzzynav_target_flags(${name})
endforeach()

# bench_export_c: rulebases/rodic_mester.fll, and two files of tests/corpus (Function terms,
# chained inference), compiled to C by our own `fuzzynav export c` at build time (double and
# --float), built as C99 with the build's flags (-O3 in release), and timed against the native
# engine and fuzzylite in one run.
if(TARGET bench_export_c)
  enable_language(C)
  set(generated ${CMAKE_CURRENT_BINARY_DIR}/export_c)
  set(generated_sources)
  foreach(pair "rodic_mester=rulebases/rodic_mester.fll"
               "approximation=tests/corpus/fll/fuzzylite_ts_approximation.fll"
               "dimmer_chained=tests/corpus/fll/fuzzylite_mamdani_SimpleDimmerChained.fll")
    string(REPLACE "=" ";" pair ${pair})
    list(GET pair 0 name)
    list(GET pair 1 file)
    set(rulebase ${PROJECT_SOURCE_DIR}/${file})
    add_custom_command(
      OUTPUT ${generated}/${name}.c ${generated}/${name}.h ${generated}/${name}_float.c ${generated}/${name}_float.h
      COMMAND $<TARGET_FILE:fuzzynav_cli> export c ${rulebase} -o ${generated} --name ${name}
      COMMAND $<TARGET_FILE:fuzzynav_cli> export c ${rulebase} -o ${generated} --name ${name}_float --float
      DEPENDS fuzzynav_cli ${rulebase}
      COMMENT "fuzzynav export c ${file} (double and --float)")
    list(APPEND generated_sources ${generated}/${name}.c ${generated}/${name}_float.c)
  endforeach()
  target_sources(bench_export_c PRIVATE ${generated_sources})
  set_source_files_properties(${generated_sources} PROPERTIES
    LANGUAGE C COMPILE_OPTIONS "-std=c99;-pedantic;-Wall;-Wextra;-Werror")
  target_include_directories(bench_export_c PRIVATE ${generated})
  target_link_libraries(bench_export_c PRIVATE m)
endif()
