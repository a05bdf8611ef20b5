// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav tune, run as a user runs it: --list-parameters, a suite tuning whose tuned rulebase
// bench measures as tune did, a data tuning, and the bad specs (usage errors exit 2, input
// errors exit 1 with FILE:LINE:COL where there is a position).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "run.hpp"

using fuzzynav::test::fresh_directory;
using fuzzynav::test::run_fuzzynav;
namespace fs = std::filesystem;

namespace {

const std::string kRulebase = "rulebases/rodic_mester.fll";
const std::string kSuite = "tests/tune/data/tiny_suite.json";

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A data file: the shipped input rows, with the outputs of the rulebase itself as the targets.
fs::path data_file(const fs::path& dir) {
  const auto outputs = run_fuzzynav({"eval", kRulebase, "--csv", "rulebases/rodic_mester.inputs.csv"});
  REQUIRE(outputs.exit_code == 0);
  std::istringstream inputs(slurp(fuzzynav::test::source_dir() + "/rulebases/rodic_mester.inputs.csv"));
  std::istringstream values(outputs.out);
  std::string a, b, text;
  while (std::getline(inputs, a) && std::getline(values, b)) text += a + "," + b + "\n";
  const fs::path file = dir / "data.csv";
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

}  // namespace

TEST_CASE("tune --list-parameters: NAME VALUE LOWER UPPER, one line each", "[cli][tune]") {
  const auto r = run_fuzzynav({"tune", kRulebase, "--list-parameters"});
  REQUIRE(r.exit_code == 0);
  std::istringstream lines(r.out);
  std::string line;
  std::size_t count = 0;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string name;
    double value = 0, lower = 0, upper = 0;
    REQUIRE(words >> name >> value >> lower >> upper);
    CHECK(lower <= value);
    CHECK(value <= upper);
    ++count;
  }
  CHECK(count == 72);
  CHECK_THAT(r.out, Catch::StartsWith("course.RIGHT.mean -1.57 -1.57 0\n"));
  CHECK_THAT(r.out, Catch::Contains("\nspeed.HIGH.mean 1.3 -0.7 3\n"));
  CHECK_THAT(r.out, Catch::Contains("\nrule.13.weight 1 0.5 1\n"));
  // With globs: only what they free, with the bounds the search uses.
  const auto speed = run_fuzzynav(
      {"tune", kRulebase, "--list-parameters", "--free", "speed.*", "--fix", "*.height", "--bounds", "0.1"});
  REQUIRE(speed.exit_code == 0);
  CHECK(std::count(speed.out.begin(), speed.out.end(), '\n') == 10);
  CHECK_THAT(speed.out, Catch::Contains("speed.HIGH.mean 1.3 0.9 1.7\n"));  // 1.3 -+ 0.1 x 4
}

TEST_CASE("tune --suite: the tuned rulebase measures under bench as tune measured it", "[cli][tune][suite]") {
  const fs::path out = fresh_directory("tune", "suite");
  const auto r =
      run_fuzzynav({"tune", kRulebase, "--suite", kSuite, "--free", "speed.*", "--fix", "*.height",
                    "--minimize", "trip_time_s", "--budget", "20", "--jobs", "2", "-o", out.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("runs/s"));
  CHECK_THAT(r.out, Catch::Contains("trip_time_s (minimize):"));
  CHECK_THAT(r.err, Catch::Contains("evaluations"));  // the progress
  for (const char* f : {"tuned.fll", "tune.json", "history.jsonl", "report.html"}) CHECK(fs::exists(out / f));
  const nlohmann::json tune = nlohmann::json::parse(slurp(out / "tune.json"));
  CHECK(tune["evaluations"].get<int>() <= 20);
  CHECK(tune["keep"][0]["metric"] == "success");
  CHECK(tune["keep"][1]["metric"] == "collisions");

  const auto bench = run_fuzzynav({"bench", kSuite, "--rulebase", (out / "tuned.fll").string(), "--quiet",
                                   "-o", (out / "bench").string()});
  REQUIRE(bench.exit_code == 0);
  double success = 0, score = 0, runs = 0;
  std::istringstream records(slurp(out / "bench" / "runs.jsonl"));
  for (std::string line; std::getline(records, line);) {
    const nlohmann::json j = nlohmann::json::parse(line);
    success += j["success"].get<bool>();
    score += j["score"].get<double>();
    ++runs;
  }
  CHECK(runs == 2);
  // The same runs as bench makes: equal means (1e-12: the sums are made in the same order).
  CHECK(tune["tuned_metrics"]["success"].get<double>() == Approx(success / runs).epsilon(1e-12));
  CHECK(tune["tuned_metrics"]["score"].get<double>() == Approx(score / runs).epsilon(1e-12));
}

TEST_CASE("tune --data: a CSV of the rulebase's own outputs costs 0 at the start", "[cli][tune][data]") {
  const fs::path out = fresh_directory("tune", "data");
  const fs::path data = data_file(out);
  const auto r = run_fuzzynav({"tune", kRulebase, "--data", data.string(), "--free", "speed.HIGH.*",
                               "--budget", "30", "--quiet", "-o", (out / "run").string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json tune = nlohmann::json::parse(slurp(out / "run" / "tune.json"));
  CHECK(tune["initial_cost"].get<double>() == 0.0);
  CHECK(tune["best_cost"].get<double>() == 0.0);
  CHECK(tune["method"] == "cmaes");
  CHECK(r.err.empty());  // --quiet
}

TEST_CASE("tune: bad specs are usage errors (2) or input errors (1), never a crash", "[cli][tune][errors]") {
  const fs::path out = fresh_directory("tune", "errors");
  const fs::path data = data_file(out);
  const std::string d = data.string(), o = (out / "x").string();
  struct Case {
    std::vector<std::string> args;
    int exit;
    std::string message;
  };
  const std::vector<Case> cases{
      {{"tune", kRulebase, "--data", d, "--budget", "0", "-o", o}, 2, "--budget must be at least 1"},
      {{"tune", kRulebase, "--data", d, "--suite", kSuite, "-o", o}, 2, "excludes"},
      {{"tune", kRulebase, "-o", o}, 2, "give one of --data DATA.csv and --suite SUITE.json"},
      {{"tune", kRulebase, "--data", d}, 2, "-o/--out DIR is required"},
      {{"tune", kRulebase, "--data", d, "--method", "simplex", "-o", o}, 2, "is not a method"},
      {{"tune", kRulebase, "--data", d, "--minimize", "rmse.speed", "--minimize", "rmse.yawrate", "--method",
        "cmaes", "-o", o},
       2,
       "optimises one objective"},
      {{"tune", kRulebase, "--suite", kSuite, "--minimize", "trip_time", "-o", o},
       2,
       "did you mean 'trip_time_s'?"},
      {{"tune", kRulebase, "--suite", kSuite, "--minimize", "wall_time_s", "-o", o}, 2, "computer's clock"},
      {{"tune", kRulebase, "--data", d, "--minimize", "score", "-o", o}, 2, "is not an objective of --data"},
      {{"tune", kRulebase, "--data", d, "--bounds", "-1", "-o", o}, 2, "--bounds"},
      {{"tune", kRulebase, "--data", d, "--seed", "-1", "-o", o}, 2, "--seed"},
      {{"tune", kRulebase, "--data", d, "--validate", kSuite, "-o", o}, 2, "--validate takes a CSV file"},
      {{"tune", kRulebase, "--suite", kSuite, "--mu", "3", "-o", o},
       2,
       "--mu must be a friction coefficient"},
      {{"tune", kRulebase, "--data", d, "--controllers", "kinematic", "-o", o}, 2, "need --suite"},
      {{"tune", kRulebase, "--data", d, "--navigator", "scenarios/navigators/paper.json", "-o", o},
       2,
       "--navigator chooses how a suite's runs sense and drive"},
      {{"tune", kRulebase, "--suite", kSuite, "--navigator", "missing.json", "-o", o}, 1, "missing.json"},
      {{"tune", kRulebase, "--data", d, "--free", "sped.*", "-o", o}, 1, "did you mean 'speed.*'?"},
      {{"tune", kRulebase, "--data", d, "--free", "speed.*", "--fix", "speed.*", "-o", o},
       1,
       "nothing to tune"},
      {{"tune", kRulebase, "--data", d, "--mirror", "-o", o}, 1, "--mirror needs a mirror map"},
      {{"tune", kRulebase, "--data", "tests/tune/data/errors/no_target.csv", "-o", o},
       1,
       "no_target.csv:1:1: error: no target column"},
      {{"tune", kRulebase, "--data", "tests/tune/data/errors/not_a_number.csv", "-o", o},
       1,
       "not_a_number.csv:3:9: error: 'abc' is not a number"},
      {{"tune", kRulebase, "--data", "missing.csv", "-o", o}, 1, "missing.csv"},
      {{"tune", "rulebases/none.fll", "--data", d, "-o", o}, 1, "none.fll"},
  };
  for (const Case& c : cases) {
    std::string line;
    for (const std::string& a : c.args) line += a + " ";
    const auto r = run_fuzzynav(c.args);
    INFO(line << "\n" << r.err);
    CHECK(r.signal == 0);
    CHECK(r.exit_code == c.exit);
    CHECK_THAT(r.err, Catch::Contains(c.message));
    if (c.exit == 2) CHECK_THAT(r.err, Catch::Contains("fuzzynav tune"));
  }
  CHECK_FALSE(fs::exists(o));  // nothing written by a run that did not start
}
