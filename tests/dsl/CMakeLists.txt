# SPDX-License-Identifier: GPL-3.0-or-later
fuzzynav_add_test(dsl
  SOURCES
    model_compare.cpp
    test_diagnostic.cpp
    test_fcl.cpp
    test_fll.cpp
    test_mirror.cpp
    test_fuzzylite_differential.cpp
    test_fis.cpp
    test_golden.cpp
    test_rule_language.cpp
    test_round_trip.cpp
    test_robustness.cpp
    test_rulebase_api.cpp
  LIBS fuzzynav::dsl PkgConfig::FUZZYLITE)
