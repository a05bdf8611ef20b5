# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_test(nav
  SOURCES test_navigator_file.cpp test_features.cpp test_distance_map.cpp test_occupancy_grid.cpp
          test_planner.cpp test_paper_identity.cpp test_behaviour.cpp
  LIBS fuzzynav::nav fuzzynav::experiment fuzzynav::sim fuzzynav::dsl nlohmann_json::nlohmann_json)
