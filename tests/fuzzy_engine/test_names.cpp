// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include "fuzzy_engine/names.hpp"

using namespace fuzzynav::fuzzy;

TEST_CASE("every enumerator has a unique fuzzylite name that maps back to it", "[names]") {
  for (const auto& [name, value] : tnorm_names()) {
    CHECK(name_of(value) == name);
    CHECK(find_name(tnorm_names(), name) == value);
  }
  for (const auto& [name, value] : snorm_names()) CHECK(find_name(snorm_names(), name) == value);
  for (const auto& [name, value] : hedge_names()) CHECK(name_of(value) == name);
  for (const auto& [name, value] : defuzzifier_names()) CHECK(name_of(value) == name);
  CHECK(tnorm_names().size() == 7);
  CHECK(snorm_names().size() == 9);
  CHECK_FALSE(find_name(tnorm_names(), "Maximum").has_value());
}

TEST_CASE("term type names follow TermShape's alternatives", "[names]") {
  CHECK(term_type_name(TermShape{Gaussian{0.0, 1.0}}) == "Gaussian");
  CHECK(term_type_name(TermShape{ZShape{0.0, 1.0}}) == "ZShape");
  CHECK(term_type_name(TermShape{Bell{0.0, 1.0, 2.0}}) == "Bell");
  CHECK(term_type_name(TermShape{Function{"x", {{FunctionOp::X, 0, 0.0}}}}) == "Function");
  CHECK(term_type_names().size() == 21);
}
