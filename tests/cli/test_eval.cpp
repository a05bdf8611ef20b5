// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav eval: outputs as text, JSON and CSV; the trace; errors naming the input.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;

namespace {

const std::string kRulebase = "tests/cli/data/rodic_mester_frozen.fll";
const std::vector<std::string> kInputs{"course=0.2",       "proximityFwd=3", "proximityBck=3",
                                       "proximityRgt=0.4", "proximityLft=3", "motion=1"};

std::vector<std::string> args(std::vector<std::string> head, const std::vector<std::string>& tail = kInputs) {
  head.insert(head.end(), tail.begin(), tail.end());
  return head;
}

std::string temp_file(const std::string& name, const std::string& content) {
  const auto path = std::filesystem::temp_directory_path() / ("fuzzynav_test_eval_" + name);
  std::ofstream(path) << content;
  return path.string();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

TEST_CASE("eval prints every output as name = value", "[cli][eval]") {
  const auto r = run_fuzzynav(args({"eval", kRulebase}));
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  const auto lines = lines_of(r.out);
  REQUIRE(lines.size() == 2);
  CHECK(lines[0].rfind("speed = ", 0) == 0);
  CHECK(lines[1].rfind("yawrate = ", 0) == 0);
}

TEST_CASE("eval --json: outputs as numbers, the native and fuzzylite backends agree", "[cli][eval]") {
  const auto native = run_fuzzynav(args({"eval", kRulebase, "--json"}));
  const auto reference = run_fuzzynav(args({"eval", kRulebase, "--json", "--backend", "fuzzylite"}));
  REQUIRE(native.exit_code == 0);
  REQUIRE(reference.exit_code == 0);
  const auto a = nlohmann::json::parse(native.out), b = nlohmann::json::parse(reference.out);
  for (const char* name : {"speed", "yawrate"}) {
    INFO(name);
    // The engines agree to 1e-9 x the output range (4 for both outputs); see the differential tests.
    CHECK(std::fabs(a["outputs"][name].get<double>() - b["outputs"][name].get<double>()) <= 4e-9);
  }
  // An obstacle close on the right (0.4 m, NEAR): the navigator turns left (positive yaw rate).
  CHECK(a["outputs"]["yawrate"].get<double>() > 0.0);
}

// The membership of course=0.2 in the rulebase's STRAIGHT term, computed here from the term's
// Gaussian parameters as written in the file (so the test follows any retuning of the MFs).
double straight_membership_at_0_2() {
  std::ifstream in(std::string(FUZZYNAV_SOURCE_DIR) + "/" + kRulebase);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string term, name, type;
    double mean = 0, sd = 0;
    if (words >> term >> name >> type >> mean >> sd && term == "term:" && name == "STRAIGHT" &&
        type == "Gaussian")
      return std::exp(-(0.2 - mean) * (0.2 - mean) / (2 * sd * sd));
  }
  FAIL("no 'term: STRAIGHT Gaussian' line in " << kRulebase);
  return 0.0;
}

TEST_CASE("eval --trace shows every rule's degree, --json --trace lists them", "[cli][eval][trace]") {
  const double straight = straight_membership_at_0_2();
  const auto text = run_fuzzynav(args({"eval", kRulebase, "--trace"}));
  REQUIRE(text.exit_code == 0);
  CHECK(text.out.find("rules (degree, * = fired):") != std::string::npos);
  CHECK(text.out.find("if course is STRAIGHT and proximityFwd is FAR") != std::string::npos);
  char shown[32];
  std::snprintf(shown, sizeof shown, "STRAIGHT %.3f", straight);  // the text trace prints 3 decimals
  CHECK(text.out.find(shown) != std::string::npos);
  const auto json = run_fuzzynav(args({"eval", kRulebase, "--json", "--trace"}));
  REQUIRE(json.exit_code == 0);
  const auto doc = nlohmann::json::parse(json.out);
  REQUIRE(doc["rules"].size() == 13);
  CHECK(doc["rules"][0]["activation"].get<double>() > 0.0);
  CHECK(doc["rules"][0]["fired"].get<bool>());
  // Same formula as the engine (std::exp of the same expression): equal to rounding.
  CHECK(std::fabs(doc["inputs"]["course"]["terms"]["STRAIGHT"].get<double>() - straight) < 1e-12);
  CHECK(doc["fuzzy_outputs"]["speed"]["aggregated"]["x"].size() == 100);
}

TEST_CASE("eval: an output no rule defines is nan (text), null (JSON)", "[cli][eval]") {
  const auto text = run_fuzzynav({"eval", "tests/cli/data/eval_nan.fll", "x=0.2"});
  REQUIRE(text.exit_code == 0);
  CHECK(text.out == "y = nan\n");
  const auto json = run_fuzzynav({"eval", "tests/cli/data/eval_nan.fll", "x=0.2", "--json"});
  CHECK(nlohmann::json::parse(json.out)["outputs"]["y"].is_null());
}

TEST_CASE("eval --csv: with and without a header, full precision, nan cells", "[cli][eval][csv]") {
  const std::string with_header = temp_file("header.csv", "x\n0.2\n0.9\n");
  const auto r = run_fuzzynav({"eval", "tests/cli/data/eval_nan.fll", "--csv", with_header});
  REQUIRE(r.exit_code == 0);
  const auto lines = lines_of(r.out);
  REQUIRE(lines.size() == 3);
  CHECK(lines[0] == "y");
  CHECK(lines[1] == "nan");
  // %.17g reads back to the exact double the text mode prints (shortest round trip).
  const auto single = run_fuzzynav({"eval", "tests/cli/data/eval_nan.fll", "x=0.9", "--json"});
  CHECK(std::stod(lines[2]) == nlohmann::json::parse(single.out)["outputs"]["y"].get<double>());

  const std::string no_header = temp_file("noheader.csv", "0.2,3,3,0.4,3,1\n-1.2,0.3,3,3,3,0.5\n");
  const auto rows = run_fuzzynav({"eval", kRulebase, "--csv", no_header});
  REQUIRE(rows.exit_code == 0);
  CHECK(lines_of(rows.out).size() == 3);
  CHECK(lines_of(rows.out)[0] == "speed,yawrate");
  // Full precision: a generic value needs 16-17 significant digits.
  CHECK(lines_of(rows.out)[1].find(',') >= 17);
  // The first row is the same as kInputs.
  const auto json = nlohmann::json::parse(run_fuzzynav(args({"eval", kRulebase, "--json"})).out);
  CHECK(std::stod(lines_of(rows.out)[1].substr(0, lines_of(rows.out)[1].find(','))) ==
        json["outputs"]["speed"].get<double>());

  // A header naming some columns, name=value for the others.
  const std::string partial = temp_file("partial.csv", "motion , course\n1, 0.2\n");
  const auto mixed = run_fuzzynav({"eval", kRulebase, "--csv", partial, "proximityFwd=3", "proximityBck=3",
                                   "proximityRgt=0.4", "proximityLft=3"});
  REQUIRE(mixed.exit_code == 0);
  CHECK(lines_of(mixed.out)[1] == lines_of(rows.out)[1]);
}

TEST_CASE("eval --csv: a bad cell is reported at FILE:LINE:COL, with nothing on stdout", "[cli][eval][csv]") {
  const std::string bad = temp_file("bad.csv", "x\n0.2\n0.3\n  zz\n");
  const auto r = run_fuzzynav({"eval", "tests/cli/data/eval_nan.fll", "--csv", bad});
  CHECK(r.exit_code == 1);
  CHECK(r.out.empty());
  CHECK(r.err.find(bad + ":4:3: error: 'zz' is not a number (input 'x')") != std::string::npos);
  CHECK(r.err.find("  ^") != std::string::npos);
  const std::string unknown = temp_file("unknown.csv", "course,motoin\n1,2\n");
  const auto u = run_fuzzynav({"eval", kRulebase, "--csv", unknown});
  CHECK(u.exit_code == 1);
  CHECK(u.err.find(unknown + ":1:8: error: unknown input 'motoin'; did you mean 'motion'?") !=
        std::string::npos);
  const std::string short_row = temp_file("short.csv", "0.2,3\n");
  const auto s = run_fuzzynav({"eval", kRulebase, "--csv", short_row});
  CHECK(s.exit_code == 1);
  CHECK(s.err.find(":1:6: error: expected 6 values, found 2") != std::string::npos);
}

TEST_CASE("eval: unknown and missing inputs exit 1, malformed and duplicate ones 2, each named",
          "[cli][eval]") {
  const auto unknown = run_fuzzynav({"eval", kRulebase, "corse=0.2"});
  CHECK(unknown.exit_code == 1);
  CHECK(unknown.err.find("unknown input 'corse'; did you mean 'course'?") != std::string::npos);
  // Malformed arguments are usage errors (exit 2): they are wrong whatever the rulebase says.
  const auto bad = run_fuzzynav({"eval", kRulebase, "course=fast"});
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("input 'course': 'fast' is not a number") != std::string::npos);
  const auto twice = run_fuzzynav(args({"eval", kRulebase, "course=0.1"}));
  CHECK(twice.exit_code == 2);
  CHECK(twice.err.find("input 'course' is given twice") != std::string::npos);
  const auto missing = run_fuzzynav({"eval", kRulebase, "course=0.1", "motion=1"});
  CHECK(missing.exit_code == 1);
  CHECK(missing.err.find("proximityFwd, proximityBck, proximityRgt, proximityLft") != std::string::npos);
  const auto no_equals = run_fuzzynav({"eval", kRulebase, "course"});
  CHECK(no_equals.exit_code == 2);
  CHECK(no_equals.out.empty());
}

TEST_CASE("eval: unreadable and defective rulebases fail with the file named", "[cli][eval]") {
  const auto none = run_fuzzynav({"eval", "no/such/file.fll", "x=1"});
  CHECK(none.exit_code == 1);
  CHECK(none.err.find("no/such/file.fll") != std::string::npos);
  const auto bad_rule = run_fuzzynav({"eval", "tests/cli/data/eval_bad_rule.fll", "x=1"});
  CHECK(bad_rule.exit_code == 1);
  // The rulebase is read by dsl/'s parser: the defect is named at its line and column.
  CHECK(bad_rule.err.find("eval_bad_rule.fll:20:17: error: unknown term 'NOPE'") != std::string::npos);
  CHECK(bad_rule.out.empty());
}

TEST_CASE("eval: --engine (alias --backend) takes the engines of run, compare and bench", "[cli][eval]") {
  const auto engine = run_fuzzynav(args({"eval", kRulebase, "--json", "--engine", "fuzzylite"}));
  const auto backend = run_fuzzynav(args({"eval", kRulebase, "--json", "--backend", "fuzzylite"}));
  REQUIRE(engine.exit_code == 0);
  CHECK(engine.out == backend.out);
  const auto bad = run_fuzzynav(args({"eval", kRulebase, "--engine", "matlab"}));
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("--engine must be one of native, fuzzylite; got 'matlab'") != std::string::npos);
}

TEST_CASE("eval: usage errors exit 2", "[cli][eval]") {
  CHECK(run_fuzzynav(args({"eval", kRulebase, "--backend", "matlab"})).exit_code == 2);
  CHECK(run_fuzzynav({"eval", kRulebase, "--csv", "x.csv", "--json"}).exit_code == 2);
  CHECK(run_fuzzynav({"eval"}).exit_code == 2);
}
