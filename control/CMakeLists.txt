# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_module(control
  SOURCES gains.cpp controller.cpp friction_estimator.cpp kinematic_controller.cpp dynamic_controller.cpp
  PUBLIC_DEPS fuzzynav::fuzzy_engine fuzzynav::vehicle)
