# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_test(tune
  SOURCES common.cpp test_parameters.cpp test_data.cpp test_optimiser.cpp test_tune.cpp
          ${PROJECT_SOURCE_DIR}/tests/fuzzy_engine/random_model.cpp
  LIBS fuzzynav::tune nlohmann_json::nlohmann_json)

# Replaces the global operator new to count allocations: its own executable.
fuzzynav_catch_main()
add_executable(test_tune_allocations $<TARGET_OBJECTS:fuzzynav_catch_main> test_allocations.cpp common.cpp)
target_link_libraries(test_tune_allocations PRIVATE Catch2::Catch2 fuzzynav::tune)
target_compile_definitions(test_tune_allocations PRIVATE FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fuzzynav_test_flags(test_tune_allocations)
catch_discover_tests(test_tune_allocations WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} EXTRA_ARGS --warn NoTests
                     TEST_PREFIX "tune: ")
