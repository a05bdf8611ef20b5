# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_test(report
  SOURCES test_svg.cpp test_plot.cpp test_map.cpp test_html_report.cpp test_number.cpp
  LIBS fuzzynav::report)
