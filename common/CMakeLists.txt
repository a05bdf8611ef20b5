# SPDX-License-Identifier: GPL-3.0-or-later
# The shared base library: diagnostics and their formatter, reading a text file with a size
# limit, and the JSON front end (nesting guard before parsing, pointer -> line:col, positioned
# parse errors). Every module that reads a file depends on it; it depends on no module.
# nlohmann-json is PRIVATE here and included only by detail/json.hpp (used by the readers'
# .cpp files, which link nlohmann_json themselves).
fuzzynav_add_module(common
  SOURCES diagnostic.cpp text_file.cpp csv.cpp json.cpp output.cpp
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
