# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_module(vehicle
  SOURCES params.cpp params_json.cpp tire.cpp model.cpp impact.cpp
  PUBLIC_DEPS Eigen3::Eigen fuzzynav::common
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
