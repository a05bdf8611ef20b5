# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_test(experiment
  SOURCES test_runner.cpp test_bench.cpp test_sweep.cpp
  LIBS fuzzynav::experiment nlohmann_json::nlohmann_json)
