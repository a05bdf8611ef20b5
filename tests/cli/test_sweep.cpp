// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav sweep, run as a user runs it: the example (both tire stiffnesses scaled on the
// paper's labyrinth), records that equal `fuzzynav run` with the same settings (navigator:
// pointers as an edited navigator file), --resume after a kill, options in the order given, and
// usage errors before anything runs.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run.hpp"
#include "sim/run_output.hpp"

using fuzzynav::test::run_fuzzynav;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) { return fuzzynav::test::fresh_directory("sweep", name); }

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<nlohmann::ordered_json> records_of(const fs::path& dir) {
  std::vector<nlohmann::ordered_json> records;
  std::istringstream in(slurp(dir / "runs.jsonl"));
  for (std::string line; std::getline(in, line);) records.push_back(nlohmann::ordered_json::parse(line));
  return records;
}

std::vector<std::string> comparable(const fs::path& dir) {
  std::vector<std::string> lines;
  for (auto record : records_of(dir)) {
    fuzzynav::sim::strip_clock_fields(record);
    lines.push_back(record.dump());
  }
  return lines;
}

// Every metric of metrics.json (wall clock aside) must be the record's, value for value.
void check_record_is_run(const nlohmann::ordered_json& record, const fs::path& run_dir) {
  const auto metrics = nlohmann::ordered_json::parse(slurp(run_dir / "metrics.json"));
  int compared = 0;
  for (const auto& item : metrics.items()) {
    if (fuzzynav::sim::is_wall_clock_metric(item.key()) || item.key() == "regions") continue;
    INFO(item.key());
    REQUIRE(record.contains(item.key()));
    CHECK(record[item.key()] == item.value());
    ++compared;
  }
  CHECK(compared > 20);
}

const std::string kLabyrinth = "scenarios/paper_labyrinth.json";
const std::string kStiffness =
    "vehicle:/tire/longitudinal/B/value,vehicle:/tire/lateral/B/value=1,0.1,0.03,0.01";

}  // namespace

TEST_CASE("sweep: the issue's example writes 8 records, summary.csv and a report", "[cli][sweep]") {
  const fs::path out = scratch("stiffness");
  const auto r = run_fuzzynav({"sweep", kLabyrinth, "--scale", kStiffness, "-o", out.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("sweep: " + kLabyrinth + ", 4 points, 8 runs (8 new)") == 0);
  CHECK(r.err.find("sweep: 8/8 runs (100%)") != std::string::npos);
  const std::vector<nlohmann::ordered_json> records = records_of(out);
  REQUIRE(records.size() == 8);
  const std::vector<double> factors{1, 0.1, 0.03, 0.01};
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& rec = records[i];
    CHECK(rec["point"] == nlohmann::ordered_json::array({factors[i / 2]}));
    CHECK(rec["controller"] == (i % 2 == 0 ? "kinematic" : "dynamic"));
    CHECK(rec["mu"] == 0.75);  // the labyrinth's floor
    // Each pointer with the value it got: Table A1's B times the factor.
    CHECK(rec["parameters"]["vehicle:/tire/longitudinal/B/value"].get<double>() == 0.0985 * factors[i / 2]);
    CHECK(rec["parameters"]["vehicle:/tire/lateral/B/value"].get<double>() == 0.1884 * factors[i / 2]);
  }
  // Factor 1 is the shipped vehicle: the robot reaches the goal with both controllers.
  CHECK(records[0]["end_reason"] == "goal_reached");
  CHECK(records[1]["end_reason"] == "goal_reached");
  const std::string csv = slurp(out / "summary.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 9);  // a header and a row per record
  CHECK(csv.rfind("x vehicle:/tire/longitudinal/B/value+vehicle:/tire/lateral/B/value,", 0) == 0);
  const std::string html = slurp(out / "report.html");
  CHECK(html.find("Trip-time ratio, dynamic / kinematic") != std::string::npos);
  CHECK(html.find("Metrics against x vehicle:/tire/longitudinal/B/value") != std::string::npos);
  CHECK(html.find("<svg") != std::string::npos);
  CHECK(fs::exists(out / "figures" / "trip_time_ratio.svg"));
  CHECK(fs::exists(out / "sweep.json"));
  CHECK_FALSE(fs::exists(out / ".fuzzynav-lock"));
}

TEST_CASE("sweep: a record equals fuzzynav run with the same settings", "[cli][sweep]") {
  const fs::path out = scratch("equal");
  const auto r = run_fuzzynav({"sweep", "scenarios/paper_s_bend_low_mu.json", "--scale",
                               "vehicle:/tire/longitudinal/B/value,vehicle:/tire/lateral/B/value=0.1",
                               "--set", "/sensors/range=1.5,2", "-o", out.string(), "--quiet"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::vector<nlohmann::ordered_json> records = records_of(out);
  REQUIRE(records.size() == 4);
  // The same settings by hand: the vehicle file with both B values times 0.1, the scenario with
  // a sensor range of 1.5 m.
  auto vehicle = nlohmann::ordered_json::parse(slurp("scenarios/vehicles/robulab10.json"));
  vehicle["tire"]["longitudinal"]["B"]["value"] =
      vehicle["tire"]["longitudinal"]["B"]["value"].get<double>() * 0.1;
  vehicle["tire"]["lateral"]["B"]["value"] = vehicle["tire"]["lateral"]["B"]["value"].get<double>() * 0.1;
  const fs::path files = scratch("equal_files");
  {
    std::ofstream(files / "vehicle.json") << vehicle.dump(2);
    auto scenario = nlohmann::ordered_json::parse(slurp("scenarios/paper_s_bend_low_mu.json"));
    scenario["sensors"]["range"] = 1.5;
    scenario["vehicle"] = (fs::current_path() / "scenarios/vehicles/robulab10.json").string();
    scenario["rulebase"] = (fs::current_path() / "rulebases/rodic_mester.fll").string();
    std::ofstream(files / "scenario.json") << scenario.dump(2);
  }
  // Record 1: point (0.1, 1.5), dynamic control.
  REQUIRE(records[1]["point"] == nlohmann::ordered_json::array({0.1, 1.5}));
  REQUIRE(records[1]["controller"] == "dynamic");
  const fs::path run_dir = files / "run";
  const auto run =
      run_fuzzynav({"run", (files / "scenario.json").string(), "--vehicle", (files / "vehicle.json").string(),
                    "--controller", "dynamic", "-o", run_dir.string()});
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  check_record_is_run(records[1], run_dir);
  // Record 2: point (0.1, 2) is the scenario's own sensors, kinematic, through --vehicle alone.
  REQUIRE(records[2]["point"] == nlohmann::ordered_json::array({0.1, 2.0}));
  const fs::path run2 = files / "run2";
  REQUIRE(run_fuzzynav({"run", "scenarios/paper_s_bend_low_mu.json", "--vehicle",
                        (files / "vehicle.json").string(), "--controller", "kinematic", "-o", run2.string()})
              .exit_code == 0);
  check_record_is_run(records[2], run2);
}

TEST_CASE("sweep: a navigator: pointer gives the record of fuzzynav run with the edited navigator file",
          "[cli][sweep]") {
  const fs::path out = scratch("navigator");
  const std::string sectors =
      "navigator:/inputs/front/range,navigator:/inputs/frontLeft/range,navigator:/inputs/frontRight/"
      "range=2,1.2";
  const auto r = run_fuzzynav({"sweep", "scenarios/paper_s_bend_low_mu.json", "--navigator",
                               "scenarios/navigators/eight_sectors.json", "--set", sectors, "--controllers",
                               "dynamic", "--quiet", "-o", out.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::vector<nlohmann::ordered_json> records = records_of(out);
  REQUIRE(records.size() == 2);
  CHECK(records[1]["parameters"]["navigator:/inputs/frontLeft/range"] == 1.2);
  CHECK(records[1]["navigator"] == "eight_sectors");
  // The front sectors' range changes the run (a shorter look ahead turns later).
  CHECK(records[0]["trip_time_s"] != records[1]["trip_time_s"]);
  // By hand: the navigator as the run resolves it, the three ranges edited, given to `run`.
  const auto dump = run_fuzzynav({"run", "scenarios/paper_s_bend_low_mu.json", "--navigator",
                                  "scenarios/navigators/eight_sectors.json", "--dump-navigator"});
  REQUIRE(dump.exit_code == 0);
  auto navigator = nlohmann::ordered_json::parse(dump.out);
  for (const char* sector : {"front", "frontLeft", "frontRight"}) navigator["inputs"][sector]["range"] = 1.2;
  const fs::path files = scratch("navigator_files");
  std::ofstream(files / "navigator.json") << navigator.dump(2);
  const auto run = run_fuzzynav({"run", "scenarios/paper_s_bend_low_mu.json", "--navigator",
                                 (files / "navigator.json").string(), "--controller", "dynamic", "-o",
                                 (files / "run").string()});
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  check_record_is_run(records[1], files / "run");
}

TEST_CASE("sweep: a rulebase that comes from the navigator follows navigator:/rulebase", "[cli][sweep]") {
  // --navigator's rulebase beats the scenario's (docs/navigation.md), so a point that sets the
  // navigator's rulebase runs it; relative to the navigator file's folder, as in the file.
  const fs::path out = scratch("navigator_rulebase");
  const std::string variant = "tests/cli/data/rodic_mester_turn_when_blocked.fll";
  const auto r = run_fuzzynav({"sweep", kLabyrinth, "--navigator", "scenarios/navigators/paper.json", "--set",
                               "navigator:/rulebase=../../rulebases/rodic_mester.fll,../../" + variant,
                               "--controllers", "dynamic", "--quiet", "-o", out.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::vector<nlohmann::ordered_json> records = records_of(out);
  REQUIRE(records.size() == 2);
  CHECK(records[0]["fingerprint"] != records[1]["fingerprint"]);
  const fs::path files = scratch("navigator_rulebase_files");
  auto navigator = nlohmann::ordered_json::parse(slurp("scenarios/navigators/paper.json"));
  navigator.erase("$schema");
  navigator["rulebase"] = (fs::current_path() / variant).string();
  std::ofstream(files / "variant.json") << navigator.dump(2);
  for (const auto& [index, args] : std::vector<std::pair<int, std::vector<std::string>>>{
           {0, {"--navigator", "scenarios/navigators/paper.json"}},
           {1, {"--navigator", (files / "variant.json").string()}}}) {
    const fs::path run_dir = files / ("run" + std::to_string(index));
    std::vector<std::string> a{"run", kLabyrinth, "--controller", "dynamic", "-o", run_dir.string()};
    a.insert(a.end(), args.begin(), args.end());
    const auto run = run_fuzzynav(a);
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    check_record_is_run(records[index], run_dir);
  }
  // The variant rulebase loses the labyrinth that the paper's solves (docs/benchmarks.md).
  CHECK(records[0]["end_reason"] == "goal_reached");
  CHECK(records[1]["end_reason"] != "goal_reached");
}

TEST_CASE("sweep: --resume after a kill gives the uninterrupted records", "[cli][sweep]") {
  const fs::path full = scratch("resume_full"), cut = scratch("resume_cut");
  const std::vector<std::string> args{"sweep",   "scenarios/paper_s_bend_low_mu.json",
                                      "--set",   "/sensors/range=2,1.2,0.8",
                                      "--mu",    "0.45,0.3",
                                      "--quiet", "-o"};
  auto with = [&](const fs::path& dir, std::vector<std::string> extra = {}) {
    std::vector<std::string> a = args;
    a.push_back(dir.string());
    a.insert(a.end(), extra.begin(), extra.end());
    return run_fuzzynav(a);
  };
  REQUIRE(with(full, {"--jobs", "2"}).exit_code == 0);
  const std::vector<std::string> runs = comparable(full);
  REQUIRE(runs.size() == 12);
  // What a kill leaves: the manifest, three whole lines and part of the fourth.
  fs::copy_file(full / "sweep.json", cut / "sweep.json");
  {
    std::istringstream in(slurp(full / "runs.jsonl"));
    std::ofstream out(cut / "runs.jsonl", std::ios::binary);
    std::string line;
    for (int i = 0; i < 3 && std::getline(in, line); ++i) out << line << "\n";
    std::getline(in, line);
    out << line.substr(0, 50);
  }
  CHECK(with(cut).exit_code == 1);  // not without --resume
  const auto resumed = with(cut, {"--resume", "--jobs", "1"});
  INFO(resumed.err);
  REQUIRE(resumed.exit_code == 0);
  CHECK(resumed.out.find("12 runs (9 new)") != std::string::npos);
  CHECK(comparable(cut) == runs);
  CHECK(slurp(cut / "summary.csv").size() > 0);
  // Resuming with other options is refused.
  std::vector<std::string> other = args;
  other[3] = "/sensors/range=2,1.2";
  other.push_back(cut.string());
  other.push_back("--resume");
  const auto refused = run_fuzzynav(other);
  CHECK(refused.exit_code == 1);
  CHECK(refused.err.find("were made by another sweep") != std::string::npos);
}

TEST_CASE("sweep: --set and --scale span the grid in the order given", "[cli][sweep]") {
  const fs::path out = scratch("order");
  const auto r = run_fuzzynav({"sweep", "scenarios/paper_s_bend_low_mu.json", "--set", "/sensors/range=2,1.5",
                               "--scale", "vehicle:/inertia/mass/value=1,1.2", "--controllers", "dynamic",
                               "--quiet", "-o", out.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::vector<nlohmann::ordered_json> records = records_of(out);
  REQUIRE(records.size() == 4);
  CHECK(records[0]["point"] == nlohmann::ordered_json::array({2.0, 1.0}));
  CHECK(records[1]["point"] == nlohmann::ordered_json::array({2.0, 1.2}));
  CHECK(records[2]["point"] == nlohmann::ordered_json::array({1.5, 1.0}));
  CHECK(records[1]["parameters"]["vehicle:/inertia/mass/value"] == 24.0);
}

TEST_CASE("sweep: bad options are usage errors naming the pointer, before anything runs", "[cli][sweep]") {
  const fs::path out = scratch("bad") / "never";
  for (const auto& [flags, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--scale", "vehicle:/tire/lateral/B/valeu=1,0.1"},
            "--scale vehicle:/tire/lateral/B/valeu: the vehicle file at point 0"},
           {{"--set", "/ground/mu=0.5,2.5"},
            "--set /ground/mu: at point 1 (/ground/mu = 2.5) the scenario is refused"},
           {{"--set", "/timing/integrator=rk4,euler"}, "--set /timing/integrator: at point 1"},
           {{"--set", "/ground=1"}, "/ground is an object, not a number"},
           {{"--scale", "/ground/mu=fast"}, "values must be numbers, got 'fast'"},
           {{"--scale", "/ground/mu=1:2:0"}, "a range's N must be a whole number"},
           {{"--set", "navigator:/gain=1"},
            "--set navigator:/gain: the resolved navigator (fuzzynav run --dump-navigator) has no /gain"},
           {{"--navigator", "scenarios/navigators/eight_sectors.json", "--set",
             "navigator:/inputs/front/rays=5,0"},
            "--set navigator:/inputs/front/rays: at point 1 (navigator:/inputs/front/rays = 0) the navigator "
            "("},
           {{"--set", "ground/mu=1"}, "is not a JSON pointer"},
           {{"--set", "/ground/mu=0.3", "--mu", "0.5"}, "and --mu both set the floor's friction"},
           {{"--mu", "0.5"}, "give at least one --set POINTERS=LIST or --scale POINTERS=LIST"},
           {{"--set", "/sensors/range=1", "--mu", "3"},
            "--mu must be a friction coefficient in (0, 2], got 3"},
           {{"--set", "/sensors/range=1", "--controllers", "pid"},
            "--controllers takes kinematic and/or dynamic"},
           {{"--set", "/sensors/range=1", "--set", "/sensors/range=2"},
            "/sensors/range is moved by two options"}}) {
    std::vector<std::string> args{"sweep", "scenarios/paper_s_bend_low_mu.json", "-o", out.string()};
    args.insert(args.end(), flags.begin(), flags.end());
    INFO(flags[0] << " " << flags[1]);
    const auto r = run_fuzzynav(args);
    CHECK(r.exit_code == 2);
    CHECK(r.err.rfind("fuzzynav sweep: error: ", 0) == 0);
    CHECK(r.err.find(message) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
  // A scenario that does not load is invalid input (1), with its position.
  const auto missing =
      run_fuzzynav({"sweep", "no_such.json", "--set", "/sensors/range=1", "-o", out.string()});
  CHECK(missing.exit_code == 1);
  CHECK_FALSE(fs::exists(out));
}
