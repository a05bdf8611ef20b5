# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_module(sim
  SOURCES scenario.cpp world.cpp sensors.cpp run.cpp run_output.cpp
          grid_path.cpp generate_world.cpp generate_maze.cpp generate_barn.cpp generate_room.cpp suite.cpp
  PUBLIC_DEPS fuzzynav::control fuzzynav::dsl fuzzynav::nav fuzzynav::common
  PRIVATE_DEPS nlohmann_json::nlohmann_json Boost::headers)
