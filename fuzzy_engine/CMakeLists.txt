# SPDX-License-Identifier: GPL-3.0-or-later
# The rulebase model, the compiled fuzzy engine and the bridge to fuzzylite (the reference).
# fuzzylite is a PRIVATE dependency: no public header includes it (fuzzylite_bridge.hpp only
# forward-declares fl::Engine).
fuzzynav_add_module(fuzzy_engine
  SOURCES names.cpp function.cpp membership.cpp engine.cpp evaluate.cpp matlab.cpp evaluator.cpp fuzzylite_bridge.cpp
          interval.cpp coverage.cpp variables.cpp benchmark.cpp
  PRIVATE_DEPS PkgConfig::FUZZYLITE)
# The hot loop calls std::exp for every Gaussian term: call it through the GOT, not the PLT.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(evaluate.cpp PROPERTIES COMPILE_OPTIONS "-fno-plt")
endif()
