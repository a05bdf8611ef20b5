// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "dsl/diagnostic.hpp"

using namespace fuzzynav::dsl;

TEST_CASE("a diagnostic prints FILE:LINE:COL, the source line and a caret", "[diagnostic]") {
  Diagnostic d{"rb.fll",
               3,
               11,
               Severity::Error,
               "unknown term 'NEER'; did you mean 'NEAR'?",
               "rule: if x is NEER then y is Z",
               ""};
  const std::string text = format(d);
  CHECK(text ==
        "rb.fll:3:11: error: unknown term 'NEER'; did you mean 'NEAR'?\n"
        "  rule: if x is NEER then y is Z\n"
        "            ^\n");
}

TEST_CASE("a very long line is cut around the column", "[diagnostic]") {
  std::string line(100000, 'a');
  line[50000] = 'X';
  Diagnostic d{"big.fll", 1, 50001, Severity::Error, "unexpected 'X'", line, ""};
  const std::string text = format(d);
  CHECK(text.size() < 400);
  // The caret sits under the X: find both on their lines and compare columns.
  const auto first_newline = text.find('\n');
  const auto second_newline = text.find('\n', first_newline + 1);
  const std::string shown = text.substr(first_newline + 1, second_newline - first_newline - 1);
  const std::string caret = text.substr(second_newline + 1);
  CHECK(shown.find('X') == caret.find('^'));
}

TEST_CASE("position_of maps byte offsets to 1-based line and column", "[diagnostic]") {
  const std::string text = "ab\ncde\r\nf";
  CHECK(position_of(text, 0).line == 1);
  CHECK(position_of(text, 4).line == 2);
  CHECK(position_of(text, 4).column == 2);
  CHECK(position_of(text, 4).line_text == "cde");
  CHECK(position_of(text, 8).line == 3);
  CHECK(position_of(text, 999).line == 3);  // clamped to the end
}

TEST_CASE("closest_name suggests plausible misspellings only", "[diagnostic]") {
  const std::vector<std::string> names{"NEAR", "FAR", "STRAIGHT"};
  CHECK(closest_name("NEER", names) == "NEAR");
  CHECK(closest_name("near", names).empty());  // case-only difference is distance 0: no "did you mean"
  CHECK(closest_name("STRAIHGT", names) == "STRAIGHT");
  CHECK(closest_name("completely-different", names).empty());
}

TEST_CASE("diagnostics serialize to JSON, even with invalid UTF-8 in a message", "[diagnostic]") {
  std::vector<Diagnostic> list{{"f.fll", 1, 2, Severity::Warning, std::string("bad byte \xff"), "", ""}};
  const std::string json = to_json(list);
  CHECK(json.find("\"severity\": \"warning\"") != std::string::npos);
  CHECK_FALSE(has_errors(list));
}
