// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;

namespace {
const std::string kVehicle = "scenarios/vehicles/robulab10.json";

std::filesystem::path fresh_directory(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("fuzzynav_test_drive_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

Csv read_csv(const std::filesystem::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream head(line);
  for (std::string cell; std::getline(head, cell, ',');) csv.header.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::vector<double> values;
    for (std::string cell; std::getline(row, cell, ',');) values.push_back(std::stod(cell));
    csv.rows.push_back(values);
  }
  return csv;
}
}  // namespace

TEST_CASE("drive --wheels writes the trace with the documented columns, one row per 10 ms", "[cli][drive]") {
  const auto dir = fresh_directory("open");
  const auto r =
      run_fuzzynav({"drive", kVehicle, "--wheels", "20,20", "--time", "10", "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const Csv csv = read_csv(dir / "trace.csv");
  for (const char* name : {"t", "x", "y", "yaw", "speed", "lateral_speed", "yaw_rate", "omega_right",
                           "omega_left", "slip_right", "slip_left", "fx_right", "fx_left"})
    CHECK(csv.column(name) >= 0);
  REQUIRE(csv.rows.size() == 1001);  // t = 0, 0.01, ..., 10
  CHECK(csv.rows[1][csv.column("t")] == Approx(0.01));
  const double speed = csv.rows.back()[csv.column("speed")];
  // Terminal speed of the slip model: just under r_t * omega = 1 m/s (0.4 % traction slip).
  CHECK(speed < 1.0);
  CHECK(speed > 0.99);
  CHECK(csv.rows.back()[csv.column("slip_right")] == Approx(1.0 - speed).epsilon(1e-6));
}

TEST_CASE("drive --controller adds the reference and the mu estimate", "[cli][drive]") {
  const auto dir = fresh_directory("closed");
  const auto r = run_fuzzynav({"drive", kVehicle, "--controller", "dynamic", "--ref", "1,0.5", "--time", "3",
                               "--mu", "0.45", "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const Csv csv = read_csv(dir / "trace.csv");
  REQUIRE(csv.column("speed_ref") >= 0);
  REQUIRE(csv.column("yaw_rate_ref") >= 0);
  REQUIRE(csv.column("mu_estimate") >= 0);
  CHECK(csv.rows.back()[csv.column("speed_ref")] == 1.0);
  CHECK(csv.rows.back()[csv.column("speed")] == Approx(1.0).epsilon(0.02));  // the 2 % of issue 7
  CHECK(csv.rows.back()[csv.column("mu_estimate")] == Approx(0.45).epsilon(0.05));
}

// The project rule (README, "The fuzzynav program"): a flag value that does not parse, or parses
// but is out of range, is a usage error (exit 2), as in run, compare and bench.
TEST_CASE("drive: out-of-range and malformed flag values are usage errors (exit 2), no partial trace",
          "[cli][drive]") {
  const auto dir = fresh_directory("bad");
  const std::string out = dir.string();
  struct Case {
    std::vector<std::string> args;
    int exit_code;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"--wheels", "20,20", "--dt", "-0.001"}, 2, "--dt"},
      {{"--wheels", "20,20", "--mu", "0"}, 2, "--mu"},
      {{"--wheels", "20,20", "--mu", "nan"}, 2, "--mu"},
      // One mu range in every command: (0, 2] (apps/cli_options.hpp, kMaxMu).
      {{"--wheels", "20,20", "--mu", "2.5"}, 2, "--mu must be a friction coefficient in (0, 2]"},
      {{"--wheels", "nan,1"}, 2, "--wheels"},
      {{"--wheels", "20,20", "--time", "-1"}, 2, "--time"},
      {{"--wheels", "20,20", "--integrator", "euler"}, 2, "vehicle, rk4, semi-implicit-euler"},
      {{"--wheels", "20"}, 2, "--wheels"},
      {{"--wheels", "a,b"}, 2, "--wheels"},
      {{"--wheels", "20,20", "--dt", "fast"}, 2, "--dt"},
      {{"--controller", "pid", "--ref", "1,0"}, 2, "kinematic, dynamic"},
      {{"--controller", "dynamic"}, 2, "--ref"},
      {{}, 2, "--wheels"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"drive", kVehicle};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.insert(args.end(), {"--out", out});
    const auto r = run_fuzzynav(args);
    INFO(args[2] << " ... -> " << r.err);
    CHECK(r.exit_code == c.exit_code);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "trace.csv"));
  }
}

TEST_CASE("drive: a vehicle file with zero mass is rejected with its JSON path", "[cli][drive]") {
  const auto dir = fresh_directory("mass");
  std::filesystem::create_directories(dir);
  std::ifstream in(fuzzynav::test::source_dir() + "/" + kVehicle);
  std::stringstream text;
  text << in.rdbuf();
  std::string content = text.str();
  const std::string from = "\"mass\": {\"value\": 20,";
  REQUIRE(content.find(from) != std::string::npos);
  content.replace(content.find(from), from.size(), "\"mass\": {\"value\": 0,");
  const auto vehicle = dir / "zero_mass.json";
  std::ofstream(vehicle) << content;
  const auto r =
      run_fuzzynav({"drive", vehicle.string(), "--wheels", "1,1", "--out", (dir / "out").string()});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("/inertia/mass") != std::string::npos);
  CHECK(r.err.find("zero_mass.json") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "out" / "trace.csv"));
}

TEST_CASE("drive --true-mu hands the floor's mu to the controller (ablation)", "[cli][drive]") {
  const auto dir = fresh_directory("true_mu");
  const auto r = run_fuzzynav({"drive", kVehicle, "--controller", "dynamic", "--ref", "1,0", "--time", "1",
                               "--mu", "0.3", "--true-mu", "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const Csv csv = read_csv(dir / "trace.csv");
  CHECK(csv.rows.back()[csv.column("mu_estimate")] == 0.3);
  CHECK(run_fuzzynav({"drive", kVehicle, "--wheels", "1,1", "--true-mu", "--out", dir.string()}).exit_code ==
        2);
}

TEST_CASE(
    "drive: --integrator takes vehicle (the file's own), rk4 and semi-implicit-euler, and -o and --output "
    "alias --out",
    "[cli][drive]") {
  const auto dir = fresh_directory("integrators");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"vehicle", "-o"}, {"rk4", "--output"}, {"semi-implicit-euler", "--out"}};
  for (const auto& [integrator, flag] : cases) {
    const auto out = dir / integrator;
    const auto r = run_fuzzynav({"drive", kVehicle, "--wheels", "5,5", "--time", "0.1", "--mu", "2",
                                 "--integrator", integrator, flag, out.string()});
    INFO(integrator << ": " << r.err);
    CHECK(r.exit_code == 0);
    CHECK(std::filesystem::exists(out / "trace.csv"));
    // The run's line names the integrator used; "vehicle" is robulab10.json's semi-implicit-euler.
    CHECK(r.out.find(integrator == "vehicle" ? "(semi-implicit-euler)" : "(" + integrator + ")") !=
          std::string::npos);
  }
}

// A vehicle the reader accepts (every value positive) whose integration blows up: a 1 mg robot
// (the idea of tests/cli/test_bad_input.cpp's diverging run). drive must end as run does on a
// numeric fault: stop there, write the trace up to the last finite state, name the time and the
// variable on one line, exit 1, and write no NaN or infinity anywhere.
TEST_CASE("drive: a vehicle that diverges stops at the divergence with a finite trace and exit 1",
          "[cli][drive]") {
  const auto dir = fresh_directory("diverge");
  std::filesystem::create_directories(dir);
  std::ifstream in(fuzzynav::test::source_dir() + "/" + kVehicle);
  std::stringstream text;
  text << in.rdbuf();
  std::string content = text.str();
  // A vehicle the reader accepts (every value plausible on its own: 0.5 m wheels, 10 kN m
  // motors) whose wheels run away under a full command: beyond 200 m/s at the rim the drive
  // stops as diverged (vehicle::beyond_physical_bounds). A 1 mg robot, which blew up the
  // integration, is refused by the reader now.
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"\"wheel_radius\": {\"value\": 0.05,",
                                            "\"wheel_radius\": {\"value\": 0.5,"},
        {"\"motor_torque_limit\": {\"value\": 3.0,", "\"motor_torque_limit\": {\"value\": 10000,"}}) {
    REQUIRE(content.find(from) != std::string::npos);
    content.replace(content.find(from), from.size(), to);
  }
  const auto vehicle = dir / "runaway.json";
  std::ofstream(vehicle) << content;
  // sim::non_finite_variable's names (sim/run.hpp).
  const std::vector<std::string> variables = {"x",
                                              "y",
                                              "yaw",
                                              "u",
                                              "v",
                                              "r",
                                              "omega_right",
                                              "omega_left",
                                              "caster_front",
                                              "caster_rear",
                                              "input.omega_right",
                                              "input.omega_left",
                                              "ground",
                                              "state",
                                              "tire forces"};
  const std::vector<std::vector<std::string>> modes = {{"--wheels", "1000,1000"},
                                                       {"--wheels", "-1000,900", "--integrator", "rk4"}};
  for (const auto& mode : modes) {
    const auto out = dir / mode[1];
    std::vector<std::string> args = {"drive", vehicle.string(), "--time", "2", "--out", out.string()};
    args.insert(args.end(), mode.begin(), mode.end());
    const auto r = run_fuzzynav(args);
    INFO(mode[1] << ": " << r.out << r.err);
    CHECK(r.signal == 0);
    CHECK(r.exit_code == 1);
    // One line on stderr naming the time and the variable.
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    const std::string lead = "diverged at t = ";
    const std::size_t at = r.err.find(lead);
    REQUIRE(at != std::string::npos);
    const double diverged_time = std::stod(r.err.substr(at + lead.size()));
    CHECK(diverged_time >= 0.0);
    CHECK(diverged_time < 2.0);  // it did stop early
    // "(non-finite VARIABLE)" or "(VARIABLE beyond its physical bound)".
    const std::size_t named = r.err.find(" s (", at);
    REQUIRE(named != std::string::npos);
    std::string variable = r.err.substr(named + 4, r.err.find(')', named) - named - 4);
    if (variable.rfind("non-finite ", 0) == 0) variable.erase(0, 11);
    const std::string bound = " beyond its physical bound";
    if (variable.size() > bound.size() && variable.substr(variable.size() - bound.size()) == bound)
      variable.resize(variable.size() - bound.size());
    CHECK(std::find(variables.begin(), variables.end(), variable) != variables.end());

    const std::regex non_finite("nan|inf", std::regex::icase);
    CHECK_FALSE(std::regex_search(r.out, non_finite));
    REQUIRE(std::filesystem::exists(out / "trace.csv"));
    std::ifstream trace_file(out / "trace.csv");
    std::stringstream trace_text;
    trace_text << trace_file.rdbuf();
    CHECK_FALSE(std::regex_search(trace_text.str(), non_finite));
    const Csv csv = read_csv(out / "trace.csv");
    REQUIRE(!csv.rows.empty());
    // Rows every 10 ms up to the last finite state: the last row is at most one row interval
    // before the divergence (1e-9 s: the t column's %.3f rounding is exact at a 1 ms step).
    const double last = csv.rows.back()[csv.column("t")];
    CHECK(last <= diverged_time + 1e-9);
    CHECK(last >= diverged_time - 0.01 - 1e-9);
    if (mode[0] == "--controller") {
      REQUIRE(std::filesystem::exists(dir / "plot.svg"));
      std::ifstream plot_file(dir / "plot.svg");
      std::stringstream plot_text;
      plot_text << plot_file.rdbuf();
      CHECK_FALSE(std::regex_search(plot_text.str(), non_finite));
    }
  }
}
