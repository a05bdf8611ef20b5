// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav validate --coverage, run as a user runs it, on the shipped rulebases.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;
using nlohmann::json;

namespace {

const std::string kMirror = "course=-course,proximityRgt<->proximityLft,yawrate=-yawrate";

bool inside(const json& box, const json& point) {
  for (const auto& [name, value] : point.items()) {
    const double x = value.get<double>();
    if (x < box[name][0].get<double>() || x > box[name][1].get<double>()) return false;
  }
  return true;
}

std::vector<std::string> strings(const json& array) {
  std::vector<std::string> out;
  for (const auto& item : array) out.push_back(item.get<std::string>());
  return out;
}

}  // namespace

TEST_CASE("validate --coverage: the paper's rulebase, 10^6 samples by default, exact and sampled agree",
          "[cli][coverage]") {
  const auto r = run_fuzzynav({"validate", "tests/cli/data/rodic_mester_frozen.fll", "--coverage", "--mirror",
                               kMirror, "--json", "--max-boxes", "0"});
  CHECK(r.exit_code == 0);  // findings are warnings: they fail only with --strict
  CHECK(r.err.empty());
  const json out = json::parse(r.out);
  const json& file = out["files"][0];
  CHECK(file["valid"] == true);
  const json& c = file["coverage"];
  CHECK(c["threshold"] == 0.1);
  CHECK(c["sampled"]["samples"] == 1000000);
  CHECK(c["inconsistent_samples"] == 0);
  // The Table 1 gap (reversing with an obstacle right behind, docs/rulebase.md): about 1.2 %.
  const double sampled = c["sampled"]["fraction"].get<double>();
  const double uncovered = c["exact"]["uncovered_fraction"].get<double>();
  const double undecided = c["exact"]["undecided_fraction"].get<double>();
  CHECK(sampled > 0.005);
  CHECK(sampled < 0.03);
  CHECK(c["exact"]["proven"] == false);
  // The exact part brackets the sampled fraction: proven-below <= sampled <= proven-below plus
  // undecided. 1e-3 allows for the quasi-random estimate's error at 10^6 points (its
  // discrepancy is far smaller; a plain random estimate of 1.2 % has a standard error of 1e-4).
  CHECK(uncovered <= sampled + 1e-3);
  CHECK(sampled <= uncovered + undecided + 1e-3);
  // Every reported weakest point (all below the threshold) lies in a reported box: all boxes
  // are listed (--max-boxes 0).
  REQUIRE(c["exact"]["uncovered"].size() == c["exact"]["uncovered_boxes"].get<std::size_t>());
  REQUIRE(c["exact"]["undecided"].size() == c["exact"]["undecided_boxes"].get<std::size_t>());
  REQUIRE_FALSE(c["sampled"]["worst"].empty());
  for (const json& worst : c["sampled"]["worst"]) {
    CHECK(worst["strongest"].get<double>() < 0.1);
    bool found = false;
    for (const json& box : c["exact"]["uncovered"]) found = found || inside(box, worst["inputs"]);
    for (const json& box : c["exact"]["undecided"]) found = found || inside(box, worst["inputs"]);
    INFO(worst.dump());
    CHECK(found);
  }
  // Per rule: 13 rules; rows 12 and 13 subsumed by 3 and 4; nothing dead or unused.
  REQUIRE(c["rules"].size() == 13);
  double strongest = 0.0;
  for (const json& rule : c["rules"]) {
    CHECK(rule["dead"] == false);
    strongest += rule["strongest_fraction"].get<double>();
  }
  CHECK(strongest == Approx(1.0));
  REQUIRE(c["subsumed"].size() == 2);
  CHECK(c["subsumed"][0]["rule"] == "12");
  CHECK(c["subsumed"][0]["by"] == "3");
  CHECK(c["subsumed"][1]["rule"] == "13");
  CHECK(c["subsumed"][1]["by"] == "4");
  CHECK(c["unused_terms"].empty());
  // Symmetry: only rows 9 and 10 (boxed in: shift right) have no mirror image; the speed is
  // exactly symmetric (rounding only), the yaw rate is not (rows 9/10), by design.
  const json& s = c["symmetry"];
  CHECK(strings(s["unmirrored_rules"]) == std::vector<std::string>{"9", "10"});
  CHECK(s["outputs"][0]["output"] == "speed");
  CHECK(s["outputs"][0]["relative"].get<double>() < 1e-9);
  CHECK(s["outputs"][1]["output"] == "yawrate");
  CHECK(s["outputs"][1]["asymmetry"].get<double>() > 1.0);
  // Each finding is a warning.
  CHECK(file["warnings"].get<std::size_t>() == c["findings"].get<std::size_t>());
}

TEST_CASE("validate --coverage: the text report and one warning per finding, at the rule's line",
          "[cli][coverage]") {
  const auto r = run_fuzzynav({"validate", "tests/cli/data/rodic_mester_frozen.fll", "--coverage", "--mirror",
                               kMirror, "--samples", "100000"});
  CHECK(r.exit_code == 0);
  // As many warnings as findings (the reader itself has none for this file).
  const auto findings_at = r.out.find("  findings: ");
  REQUIRE(findings_at != std::string::npos);
  const std::string findings =
      r.out.substr(findings_at + 12, r.out.find('\n', findings_at) - findings_at - 12);
  CHECK(std::stoi(findings) >= 5);  // the gap, two subsumed rules, rows 9 and 10 without an image
  CHECK(r.out.rfind("tests/cli/data/rodic_mester_frozen.fll: valid (6 inputs, 2 outputs, 13 rules, " +
                        findings + " warnings)\n",
                    0) == 0);
  CHECK(r.out.find("coverage (threshold 0.1") != std::string::npos);
  CHECK(r.out.find("sampled: 100000 quasi-random points (seed 1)") != std::string::npos);
  CHECK(r.out.find("exact: not proven") != std::string::npos);
  CHECK(r.out.find("0 inconsistent") != std::string::npos);
  CHECK(r.out.find("subsumed rules: 12 by 3 (proven), 13 by 4 (proven)") != std::string::npos);
  CHECK(r.out.find("rules without a mirror image: 9, 10") != std::string::npos);
  // Rule 12 is line 94 of the file; the caret display shows the rule.
  CHECK(r.err.find("tests/cli/data/rodic_mester_frozen.fll:94:9: warning: coverage: rule 12 is subsumed by "
                   "rule 3 (proven)") != std::string::npos);
  CHECK(r.err.find("tests/cli/data/rodic_mester_frozen.fll: warning: coverage: the strongest rule activation "
                   "is below 0.1") != std::string::npos);

  const auto strict = run_fuzzynav({"validate", "tests/cli/data/rodic_mester_frozen.fll", "--coverage",
                                    "--mirror", kMirror, "--samples", "100000", "--strict"});
  CHECK(strict.exit_code == 1);
  CHECK(strict.out.rfind(
            "tests/cli/data/rodic_mester_frozen.fll: invalid with --strict (" + findings + " warnings)\n",
            0) == 0);
}

TEST_CASE("validate --coverage: the as-printed table's asymmetry", "[cli][coverage]") {
  const auto printed = run_fuzzynav({"validate", "rulebases/rodic_mester_as_printed.fll", "--coverage",
                                     "--mirror", kMirror, "--samples", "100000", "--json"});
  CHECK(printed.exit_code == 0);
  const json p = json::parse(printed.out)["files"][0]["coverage"]["symmetry"];
  // Rows 4 and 13 test the right side where their mirror images (3, 12) need the left, row 5
  // tests one side only: seven rules without an image instead of two.
  CHECK(strings(p["unmirrored_rules"]) == std::vector<std::string>{"3", "4", "5", "9", "10", "12", "13"});
  // The speed, exactly symmetric in the symmetric reading, is not: a wall on the left does not
  // slow the robot down (docs/rulebase.md measured 0.38 m/s).
  CHECK(p["outputs"][0]["output"] == "speed");
  CHECK(p["outputs"][0]["asymmetry"].get<double>() > 0.2);
}

TEST_CASE("validate --coverage: the JSON twin declares its mirror map in properties", "[cli][coverage]") {
  const auto r = run_fuzzynav(
      {"validate", "tests/cli/data/rodic_mester_frozen.json", "--coverage", "--samples", "20000", "--json"});
  CHECK(r.exit_code == 0);
  const json s = json::parse(r.out)["files"][0]["coverage"]["symmetry"];
  REQUIRE(s.is_object());
  CHECK(s["mirror"] == "course -> -course, proximityRgt <-> proximityLft, yawrate -> -yawrate");
  CHECK(strings(s["unmirrored_rules"]) == std::vector<std::string>{"9", "10"});
  // An FLL file without properties gets no symmetry check unless --mirror is given.
  const auto fll = run_fuzzynav(
      {"validate", "tests/cli/data/rodic_mester_frozen.fll", "--coverage", "--samples", "20000"});
  CHECK(fll.exit_code == 0);
  CHECK(fll.out.find("symmetry: not checked") != std::string::npos);
}

TEST_CASE("validate --coverage: a declared mirror map that names no variable is invalid input",
          "[cli][coverage]") {
  const auto r = run_fuzzynav({"validate", "tests/cli/data/coverage_bad_mirror.fll", "--coverage"});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find(
            "tests/cli/data/coverage_bad_mirror.fll: error: coverage: properties.mirror: the image '-nope' "
            "of 'x' is not a variable of the rulebase") != std::string::npos);
  CHECK(r.out == "tests/cli/data/coverage_bad_mirror.fll: invalid (1 error, 0 warnings)\n");
}

TEST_CASE("validate --coverage: bad flag values are usage errors", "[cli][coverage]") {
  const std::string file = "tests/cli/data/rodic_mester_frozen.fll";
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"validate", file, "--threshold", "0.2"},  // needs --coverage
           {"validate", file, "--coverage", "--threshold", "0"},
           {"validate", file, "--coverage", "--threshold", "1.5"},
           {"validate", file, "--coverage", "--samples", "0"},
           {"validate", file, "--coverage", "--mirror", "course=-cours"},
           {"validate", file, "--coverage", "--mirror", "course"},
       }) {
    const auto r = run_fuzzynav(args);
    INFO(args.back() << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.rfind("fuzzynav validate: error: ", 0) == 0);
  }
}
