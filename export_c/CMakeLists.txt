# SPDX-License-Identifier: GPL-3.0-or-later
# The C exporter (`fuzzynav export c`, docs/export-c.md): a rulebase model -> dependency-free C99,
# specialised to its terms and rules. Depends on the engine only (for the model, the membership
# functions that pre-sample output terms, and fuzzy::compile, which validates the model first).
# benchmark.cpp (`fuzzynav bench-engine --c`) builds an export with the system's C compiler and
# loads it (dlopen: CMAKE_DL_LIBS).
fuzzynav_add_module(export_c
  SOURCES export_c.cpp benchmark.cpp detail/c_code.cpp detail/terms.cpp detail/fuzzylite.cpp detail/matlab.cpp
          detail/function_c.cpp
  PUBLIC_DEPS fuzzynav::fuzzy_engine)
target_link_libraries(fuzzynav_export_c PRIVATE ${CMAKE_DL_LIBS})
