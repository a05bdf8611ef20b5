# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_test(fuzzy_engine
  SOURCES test_names.cpp test_function.cpp test_terms.cpp test_operators.cpp test_engine.cpp test_matlab.cpp random_model.cpp
          test_terms_vs_fuzzylite.cpp test_engine_vs_fuzzylite.cpp test_interval.cpp test_coverage.cpp test_variables.cpp
          test_batch.cpp
  LIBS fuzzynav::fuzzy_engine PkgConfig::FUZZYLITE)

# Replaces the global operator new to count allocations: its own executable.
fuzzynav_catch_main()
add_executable(test_fuzzy_engine_allocations $<TARGET_OBJECTS:fuzzynav_catch_main>
               test_allocations.cpp random_model.cpp)
target_link_libraries(test_fuzzy_engine_allocations PRIVATE Catch2::Catch2 fuzzynav::fuzzy_engine)
target_compile_definitions(test_fuzzy_engine_allocations PRIVATE FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fuzzynav_test_flags(test_fuzzy_engine_allocations)
catch_discover_tests(test_fuzzy_engine_allocations WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} EXTRA_ARGS --warn NoTests
                     TEST_PREFIX "fuzzy_engine: ")
