# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_test(common
  SOURCES test_text_file.cpp test_json.cpp test_csv.cpp
  LIBS fuzzynav::common nlohmann_json::nlohmann_json)
