# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_module(report
  SOURCES svg.cpp plot.cpp map.cpp navigation_layers.cpp html_report.cpp detail/number.cpp
  PUBLIC_DEPS fuzzynav::sim)
