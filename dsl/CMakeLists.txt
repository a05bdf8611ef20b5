# SPDX-License-Identifier: GPL-3.0-or-later
# The rulebase language: X3 grammars (FLL structure, rule language; one per translation unit),
# the compile pass to fuzzy::EngineModel, JSON and .fis mapping, writers. Internals live in
# detail/ (not installed); the public API is rulebase.hpp and diagnostic.hpp
# (which forwards to common/diagnostic.hpp).
fuzzynav_add_module(dsl
  SOURCES
    rulebase.cpp
    mirror.cpp
    detail/compile.cpp
    detail/error_handler.cpp
    detail/fcl.cpp
    detail/fcl_reader.cpp
    detail/fcl_writer.cpp
    detail/fis.cpp
    detail/fis_mapping.cpp
    detail/fis_reader.cpp
    detail/fis_writer.cpp
    detail/fll.cpp
    detail/fll_reader.cpp
    detail/fll_writer.cpp
    detail/formula.cpp
    detail/formula_compile.cpp
    detail/json_reader.cpp
    detail/json_writer.cpp
    detail/membership.cpp
    detail/numbers.cpp
    detail/rule.cpp
    detail/rule_compile.cpp
    detail/rule_format.cpp
    detail/source.cpp
    detail/spec.cpp
  PUBLIC_DEPS fuzzynav::fuzzy_engine fuzzynav::common
  PRIVATE_DEPS nlohmann_json::nlohmann_json Boost::headers)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # clang (not g++) warns on Spirit X3's `a >> b > c` (-Woverloaded-shift-op-parentheses): the
  # precedence is X3's documented idiom (>> binds tighter than >, as intended), so the warning
  # is off for the grammar library when clang builds it. Added after the project's -Wall.
  target_compile_options(fuzzynav_dsl PRIVATE -Wno-overloaded-shift-op-parentheses)
endif()
