# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_test(control
  SOURCES test_gains.cpp test_controllers.cpp
  LIBS fuzzynav::control)
