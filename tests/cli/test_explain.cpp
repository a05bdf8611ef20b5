// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav explain RUN_DIR --at T: the step it explains is the run's (trace.csv agrees), `eval`
// at its inputs gives its outputs, and bad input is refused with the README's exit statuses.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <vector>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run.hpp"

using fuzzynav::test::fresh_directory;
using fuzzynav::test::run_fuzzynav;

namespace {

// The S-bend with the planned navigator (map, planner, recovery): about 20 s simulated, well
// under a second of CPU.
const std::string kScenario = "scenarios/paper_s_bend_low_mu.json";
const std::string kNavigator = "scenarios/navigators/planned.json";

std::filesystem::path planned_run() {
  const auto dir = fresh_directory("explain", "planned");
  const auto r = run_fuzzynav({"run", kScenario, "--navigator", kNavigator, "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return dir;
}

// trace.csv as a header and rows of cells.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    FAIL("trace.csv has no column " << name);
    return 0;
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

Csv read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  Csv csv;
  std::string line;
  std::getline(in, line);
  csv.header = split(line);
  while (std::getline(in, line))
    if (!line.empty()) csv.rows.push_back(split(line));
  return csv;
}

// Every file of a directory with its size and time of last change: what "nothing written" checks.
std::map<std::string, std::pair<std::uintmax_t, std::filesystem::file_time_type>> listing(
    const std::filesystem::path& dir) {
  std::map<std::string, std::pair<std::uintmax_t, std::filesystem::file_time_type>> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    files[entry.path().filename().string()] = {entry.file_size(), entry.last_write_time()};
  return files;
}

}  // namespace

TEST_CASE("explain --at a time as trace.csv prints it selects that very step", "[cli][explain]") {
  const auto dir = planned_run();
  const Csv trace = read_csv(dir / "trace.csv");
  REQUIRE(trace.rows.size() > 100);
  // Step times are k * dt, which often lands just above the decimal time trace.csv prints
  // (0.35 is 0.350000000000000033 as 350 * 0.001): the printed time must still select its row.
  // Every 37th row (navigation steps: the S-bend traces every one; the last row is the run's
  // final state, not a navigation step, and is checked below).
  for (std::size_t i = 1; i + 1 < trace.rows.size(); i += 37) {
    const std::string printed = trace.rows[i][trace.column("t")];
    INFO("row " << i << ", t = " << printed);
    const auto r = run_fuzzynav({"explain", dir.string(), "--at", printed, "--json"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const nlohmann::json x = nlohmann::json::parse(r.out);
    // trace.csv writes 10 significant digits: the step's time agrees to that.
    CHECK(x["time"].get<double>() == Approx(std::stod(printed)).margin(1e-9));
  }
  // The run's end as trace.csv prints it: the last navigation step, within one period (50 ms).
  const std::string end = trace.rows.back()[trace.column("t")];
  const auto r = run_fuzzynav({"explain", dir.string(), "--at", end, "--json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const double step = nlohmann::json::parse(r.out)["time"].get<double>();
  CHECK(step <= std::stod(end) + 1e-9);
  CHECK(step > std::stod(end) - 0.05 - 1e-9);
}

TEST_CASE("explain --json: the step at or before T, as trace.csv recorded it", "[cli][explain]") {
  const auto dir = planned_run();
  const Csv trace = read_csv(dir / "trace.csv");
  REQUIRE(trace.rows.size() > 100);
  // A row in the middle of the run (trace rows are navigation steps: the S-bend traces every one).
  const std::vector<std::string>& row = trace.rows[trace.rows.size() / 2];
  const double row_time = std::stod(row[trace.column("t")]);
  // Asked a little after the row's step (less than a navigation period of 50 ms): that step.
  const double asked = row_time + 0.02;
  const auto before = listing(dir);
  const auto r = run_fuzzynav({"explain", dir.string(), "--at", std::to_string(asked), "--json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK((listing(dir) == before));  // explain writes nothing
  const nlohmann::json x = nlohmann::json::parse(r.out);
  // trace.csv writes 10 significant digits: values agree to that.
  CHECK(x["time"].get<double>() == Approx(row_time).margin(1e-9));
  CHECK(x["time"].get<double>() <= asked);
  REQUIRE(x["inputs"].is_object());
  REQUIRE(x["inputs"].size() >= 4);
  for (const auto& [name, value] : x["inputs"].items()) {
    INFO(name);
    CHECK(value.get<double>() == Approx(std::stod(row[trace.column(name)])).epsilon(1e-8).margin(1e-9));
  }
  CHECK(x["goal"]["x"].get<double>() == Approx(std::stod(row[trace.column("goal_x")])).margin(1e-8));
  CHECK(x["goal"]["y"].get<double>() == Approx(std::stod(row[trace.column("goal_y")])).margin(1e-8));
  CHECK(x["nav_state"].get<std::string>() == row[trace.column("nav_state")]);
  CHECK(x["outputs"].size() >= 2);
  REQUIRE(x["rules"].is_array());
  CHECK(!x["rules"].empty());
  bool fired = false;
  for (const auto& rule : x["rules"]) {
    CHECK(rule.contains("rule"));
    CHECK(rule.contains("activation"));
    fired = fired || rule["fired"].get<bool>();
  }
  CHECK(fired);  // the robot was moving: some rule fired
  // Every feature names the input it became, and that input's value is the one in "inputs".
  for (const auto& f : x["features"]) CHECK(f["input_value"] == x["inputs"][f["input"].get<std::string>()]);
  CHECK(x["layers"]["map_cells_known"].get<long>() > 0);  // planned.json maps
}

TEST_CASE("explain --json: eval at its inputs gives its outputs", "[cli][explain]") {
  const auto dir = planned_run();
  for (const char* at : {"0", "3.3", "11.01"}) {
    INFO("--at " << at);
    const auto r = run_fuzzynav({"explain", dir.string(), "--at", at, "--json"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const nlohmann::json x = nlohmann::json::parse(r.out);
    std::vector<std::string> args = {"eval", x["rulebase"].get<std::string>(), "--json"};
    for (const auto& [name, value] : x["inputs"].items()) args.push_back(name + "=" + value.dump());
    const auto e = run_fuzzynav(args);
    INFO(e.err);
    REQUIRE(e.exit_code == 0);
    const nlohmann::json outputs = nlohmann::json::parse(e.out)["outputs"];
    REQUIRE(outputs.size() == x["outputs"].size());
    // The same engine at the same inputs (JSON numbers round-trip exactly): the same outputs.
    for (const auto& [name, value] : x["outputs"].items()) {
      INFO(name);
      CHECK(outputs[name].get<double>() == value.get<double>());
    }
  }
}

TEST_CASE("explain prints the pose, the features, the rule trace and the sub-goal", "[cli][explain]") {
  const auto dir = planned_run();
  const auto r = run_fuzzynav({"explain", dir.string(), "--at", "6"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* part :
       {"navigation step at 6.000 s", "pose: x ", "navigator state: ", "goal (",
        "features -> rulebase inputs:", "inputs:\n", "rules (degree, * = fired):", "outputs:\n"})
    CHECK(r.out.find(part) != std::string::npos);
  // The rule lines are eval --trace's: the same rulebase at the same inputs prints them alike.
  const auto j = nlohmann::json::parse(run_fuzzynav({"explain", dir.string(), "--at", "6", "--json"}).out);
  std::vector<std::string> args = {"eval", j["rulebase"].get<std::string>(), "--trace"};
  for (const auto& [name, value] : j["inputs"].items()) args.push_back(name + "=" + value.dump());
  const auto e = run_fuzzynav(args);
  REQUIRE(e.exit_code == 0);
  const std::size_t rules = e.out.find("rules (degree");
  REQUIRE(rules != std::string::npos);
  CHECK(r.out.find(e.out.substr(rules)) != std::string::npos);
}

TEST_CASE("explain refuses a repeat that does not retrace trace.csv", "[cli][explain]") {
  // As if the rulebase had been edited after the run: the recorded course at one step no longer
  // matches what the repeat computes there.
  const auto dir = planned_run();
  const Csv trace = read_csv(dir / "trace.csv");
  const std::size_t row = trace.rows.size() / 3, course = trace.column("course");
  const std::string printed = trace.rows[row][course];
  std::ifstream in(dir / "trace.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  in.close();
  std::vector<std::string> cells = split(lines[row + 1]);
  cells[course] = std::to_string(std::stod(printed) + 0.25);
  std::string edited;
  for (std::size_t i = 0; i < cells.size(); ++i) edited += (i ? "," : "") + cells[i];
  lines[row + 1] = edited;
  {
    std::ofstream out(dir / "trace.csv", std::ios::trunc);
    for (const std::string& line : lines) out << line << "\n";
  }
  const std::string t = trace.rows[row][trace.column("t")];
  const auto r = run_fuzzynav({"explain", dir.string(), "--at", t});
  CHECK(r.exit_code == 1);
  CHECK(r.out.empty());
  CHECK(r.err.find("does not retrace") != std::string::npos);
  CHECK(r.err.find("course: trace.csv") != std::string::npos);
  // Another step, untouched, is still explained.
  const auto other = run_fuzzynav({"explain", dir.string(), "--at", trace.rows[row / 2][trace.column("t")]});
  INFO(other.err);
  CHECK(other.exit_code == 0);
}

TEST_CASE("explain refuses bad input and writes nothing", "[cli][explain]") {
  const auto dir = planned_run();
  const auto before = listing(dir);
  SECTION("a directory without scenario.json") {
    const auto empty = fresh_directory("explain", "empty");
    std::filesystem::create_directories(empty);
    const auto r = run_fuzzynav({"explain", empty.string(), "--at", "1"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("no scenario.json") != std::string::npos);
    CHECK(r.out.empty());
    CHECK(std::filesystem::is_empty(empty));
  }
  SECTION("no such directory") {
    const auto r = run_fuzzynav({"explain", (dir / "nope").string(), "--at", "1"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("no such directory") != std::string::npos);
  }
  SECTION("T after the run's end") {
    const auto r = run_fuzzynav({"explain", dir.string(), "--at", "100000"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("after the run's end") != std::string::npos);
    CHECK(r.out.empty());
  }
  SECTION("T before the start") {
    const auto r = run_fuzzynav({"explain", dir.string(), "--at", "-1"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("outside the run") != std::string::npos);
  }
  SECTION("T not a number") {
    for (const char* at : {"abc", "1.5s", "", "nan", "inf"}) {
      INFO(at);
      const auto r = run_fuzzynav({"explain", dir.string(), "--at", at});
      CHECK(r.exit_code == 2);
      CHECK(r.err.find("--at must be a time in seconds") != std::string::npos);
    }
  }
  SECTION("no --at") {
    const auto r = run_fuzzynav({"explain", dir.string()});
    CHECK(r.exit_code == 2);
  }
  CHECK((listing(dir) == before));
}
