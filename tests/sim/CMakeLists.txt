# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_test(sim
  SOURCES test_output.cpp test_scenario.cpp test_world.cpp test_sensors.cpp
          test_random.cpp test_shipped_scenarios.cpp test_run.cpp test_shipped_runs.cpp run_fixture.cpp
          test_grid_path.cpp test_generate.cpp test_suite.cpp
  LIBS fuzzynav::sim nlohmann_json::nlohmann_json)
# Its own executable: it replaces the global operator new to count allocations.
fuzzynav_add_test(sim_allocations
  SOURCES test_run_allocations.cpp run_fixture.cpp
  LIBS fuzzynav::sim)
