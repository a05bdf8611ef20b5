# SPDX-License-Identifier: GPL-3.0-or-later
# The navigation layers between the sensors and the rulebase (issue 14, docs/navigation.md):
# navigator files and the feature catalogue, the occupancy grid with its incremental distance
# transform, the D* Lite / A* planner, the recovery machine, and the per-run NavigatorState
# that runs them and the rulebase. Depends on fuzzy_engine (the evaluator) and common (the
# JSON front end, diagnostics) only: sim converts its world-side types at the boundary.
fuzzynav_add_module(nav
  SOURCES navigator_reader.cpp distance_map.cpp occupancy_grid.cpp planner.cpp state.cpp
  PUBLIC_DEPS fuzzynav::fuzzy_engine fuzzynav::common
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
