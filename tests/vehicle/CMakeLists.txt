# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_test(vehicle
  SOURCES test_params.cpp test_tire.cpp test_dynamics.cpp test_impact.cpp
  LIBS fuzzynav::vehicle)
