// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav validate, run as a user runs it.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;

namespace {
const std::string kErrors = "tests/dsl/data/errors/";
}

TEST_CASE("validate: a valid rulebase exits 0 and says what it holds", "[cli][validate]") {
  const auto r = run_fuzzynav({"validate", "tests/dsl/data/valid/fuzzylite_style.fll"});
  CHECK(r.exit_code == 0);
  CHECK(r.out ==
        "tests/dsl/data/valid/fuzzylite_style.fll: valid (1 input, 1 output, 2 rules, 0 warnings)\n");
  CHECK(r.err.empty());
}

TEST_CASE("validate: errors go to stderr as FILE:LINE:COL with a caret, exit 1", "[cli][validate]") {
  const auto r = run_fuzzynav({"validate", kErrors + "unknown_term.fll"});
  CHECK(r.exit_code == 1);
  CHECK(r.err.rfind(
            "tests/dsl/data/errors/unknown_term.fll:17:24: error: unknown term 'NEER' of input variable "
            "'distance'; did you mean 'NEAR'?\n    rule: if distance is NEER then speed is SLOW\n",
            0) == 0);
  CHECK(r.out == "tests/dsl/data/errors/unknown_term.fll: invalid (2 errors, 0 warnings)\n");
}

TEST_CASE("validate: warnings do not fail, unless --strict", "[cli][validate]") {
  const auto plain = run_fuzzynav({"validate", kErrors + "unused_term.fll"});
  CHECK(plain.exit_code == 0);
  CHECK(plain.err.find("warning: term 'MEDIUM'") != std::string::npos);
  const auto strict = run_fuzzynav({"validate", "--strict", kErrors + "unused_term.fll"});
  CHECK(strict.exit_code == 1);
  CHECK(strict.out == "tests/dsl/data/errors/unused_term.fll: invalid with --strict (2 warnings)\n");
}

TEST_CASE("validate: several files, one result each, any invalid file fails the run", "[cli][validate]") {
  const auto r = run_fuzzynav({"validate", "tests/dsl/data/valid/activations.fll",
                               kErrors + "missing_then.fll", "tests/dsl/data/valid/takagi_sugeno.fll"});
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("activations.fll: valid") != std::string::npos);
  CHECK(r.out.find("missing_then.fll: invalid (1 error, 0 warnings)") != std::string::npos);
  CHECK(r.out.find("takagi_sugeno.fll: valid") != std::string::npos);
}

TEST_CASE("validate --json: the diagnostics as JSON on stdout, nothing on stderr", "[cli][validate]") {
  const auto r = run_fuzzynav(
      {"validate", "--json", kErrors + "missing_then.fll", "tests/dsl/data/valid/all_terms.fll"});
  CHECK(r.exit_code == 1);
  CHECK(r.err.empty());
  const auto json = nlohmann::json::parse(r.out);
  CHECK(json["valid"] == false);
  REQUIRE(json["files"].size() == 2);
  const auto& bad = json["files"][0];
  CHECK(bad["valid"] == false);
  CHECK(bad["errors"] == 1);
  REQUIRE(bad["diagnostics"].size() == 1);
  CHECK(bad["diagnostics"][0]["line"] == 17);
  CHECK(bad["diagnostics"][0]["column"] == 29);
  CHECK(bad["diagnostics"][0]["severity"] == "error");
  CHECK(bad["diagnostics"][0]["message"] == "expected 'then', found 'speed'");
  const auto& good = json["files"][1];
  CHECK(good["valid"] == true);
  CHECK(good["format"] == "FLL");
  CHECK(good["inputs"] == 3);
  CHECK(good["rules"] == 8);
}

TEST_CASE("validate: missing, binary and unknown-format files are invalid input, not crashes",
          "[cli][validate]") {
  for (const std::string& file :
       std::vector<std::string>{"no/such/file.fll", kErrors + "binary.fll", "README.md"}) {
    const auto r = run_fuzzynav({"validate", file});
    CHECK(r.exit_code == 1);
    CHECK(r.signal == 0);
    // "FILE: error: " or, where the defect has a position (the binary file's NUL byte),
    // "FILE:LINE:COL: error: ".
    CHECK(r.err.rfind(file + ":", 0) == 0);
    CHECK(r.err.find(": error: ") != std::string::npos);
  }
}

TEST_CASE("validate: the shipped rulebase is valid", "[cli][validate]") {
  const auto r = run_fuzzynav({"validate", "tests/cli/data/rodic_mester_frozen.fll"});
  CHECK(r.exit_code == 0);
  CHECK(r.out.rfind("tests/cli/data/rodic_mester_frozen.fll: valid (6 inputs, 2 outputs, 13 rules", 0) == 0);
}

TEST_CASE("validate: no file is a usage error", "[cli][validate]") {
  const auto r = run_fuzzynav({"validate"});
  CHECK(r.exit_code == 2);
}

TEST_CASE("validate --coverage: a negative seed or sample count is a usage error", "[cli][validate]") {
  for (const std::string flag : {"--seed", "--samples", "--budget", "--max-boxes"}) {
    const auto r =
        run_fuzzynav({"validate", "tests/cli/data/rodic_mester_frozen.fll", "--coverage", flag, "-1"});
    INFO(flag << ": " << r.err);
    CHECK(r.exit_code == 2);
    // "must be a whole number >= 0" or, for a count with limits, "... from MIN to MAX".
    CHECK(r.err.find("fuzzynav validate: error: " + flag + ": must be a whole number ") != std::string::npos);
    CHECK(r.err.find(", got -1") != std::string::npos);
  }
}
