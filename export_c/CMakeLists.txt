# SPDX-License-Identifier: GPL-3.0-or-later
# The C exporter (`fuzzynav export c`, docs/export-c.md): a rulebase model -> dependency-free C99,
# specialised to its terms and rules. Depends on the engine only (for the model, the membership
# functions that pre-sample output terms, and fuzzy::compile, which validates the model first).
fuzzynav_add_module(export_c
  SOURCES export_c.cpp detail/c_code.cpp detail/terms.cpp detail/fuzzylite.cpp detail/matlab.cpp detail/function_c.cpp
  PUBLIC_DEPS fuzzynav::fuzzy_engine)
