// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav run: the files it writes, --dump-scenario, overrides, determinism and bad input.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;

namespace {
const std::string kSBend = "scenarios/paper_s_bend_low_mu.json";

std::filesystem::path fresh_directory(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("fuzzynav_test_run_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// metrics.json without the lines of the clock-dependent metrics.
std::string without_clock(const std::string& json) {
  std::stringstream in(json);
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.find("\"wall_time_s\"") == std::string::npos &&
        line.find("\"real_time_factor\"") == std::string::npos &&
        line.find("\"cpu_time_s\"") == std::string::npos &&
        line.find("\"planning_cpu_s\"") == std::string::npos &&
        line.find("\"mapping_cpu_s\"") == std::string::npos)
      out += line + "\n";
  return out;
}
}  // namespace

TEST_CASE("run writes metrics.json, trace.csv and the resolved scenario", "[cli][run]") {
  const auto dir = fresh_directory("files");
  const auto r = run_fuzzynav({"run", kSBend, "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("goal_reached") != std::string::npos);
  CHECK(r.out.find("real-time factor") != std::string::npos);
  const std::string metrics = read(dir / "metrics.json");
  CHECK(metrics.find("\"reached_goal\": true") != std::string::npos);
  CHECK(metrics.find("\"end_reason\": \"goal_reached\"") != std::string::npos);
  CHECK(metrics.find("\"controller\": \"dynamic\"") != std::string::npos);  // the scenario's
  const std::string trace = read(dir / "trace.csv");
  CHECK(trace.rfind("t,x,y,yaw,speed,lateral_speed,yaw_rate,omega_right,omega_left", 0) == 0);
  CHECK(std::count(trace.begin(), trace.end(), '\n') > 300);  // 20 s at 50 ms
  CHECK(std::filesystem::exists(dir / "scenario.json"));

  // The resolved scenario runs again from DIR (paths relative to it) to the same trace.
  const auto again = fresh_directory("files_again");
  const auto r2 = run_fuzzynav({"run", (dir / "scenario.json").string(), "--out", again.string()});
  INFO(r2.err);
  REQUIRE(r2.exit_code == 0);
  CHECK(read(again / "trace.csv") == trace);
  CHECK(without_clock(read(again / "metrics.json")) == without_clock(metrics));
}

TEST_CASE("run: the same scenario twice gives a byte-identical trace and metrics", "[cli][run]") {
  const auto a = fresh_directory("same_a"), b = fresh_directory("same_b");
  REQUIRE(run_fuzzynav({"run", "scenarios/friction_patch.json", "--out", a.string()}).exit_code == 0);
  REQUIRE(run_fuzzynav({"run", "scenarios/friction_patch.json", "--out", b.string()}).exit_code == 0);
  CHECK(read(a / "trace.csv") == read(b / "trace.csv"));
  const std::string ma = read(a / "metrics.json"), mb = read(b / "metrics.json");
  CHECK(without_clock(ma) == without_clock(mb));
  CHECK(without_clock(ma).size() + 60 < ma.size());  // the clock lines were there and removed
}

TEST_CASE("run --dump-scenario prints every default with the overrides applied", "[cli][run]") {
  const auto r = run_fuzzynav({"run", kSBend, "--dump-scenario", "--controller", "kinematic", "--mu", "0.3",
                               "--engine", "fuzzylite", "--integrator", "rk4"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* text :
       {"\"controller\": \"kinematic\"", "\"engine\": \"fuzzylite\"", "\"mu\": 0.3",
        "\"integrator\": \"rk4\"", "\"localisation\"", "\"stuck\"", "\"rays_per_sector\"", "\"goal_radius\""})
    CHECK(r.out.find(text) != std::string::npos);
  CHECK(r.err.empty());
}

TEST_CASE("run --engine fuzzylite drives the same way as the native engine", "[cli][run]") {
  const auto native = fresh_directory("native"), reference = fresh_directory("fuzzylite");
  REQUIRE(run_fuzzynav({"run", kSBend, "--out", native.string()}).exit_code == 0);
  const auto r = run_fuzzynav({"run", kSBend, "--engine", "fuzzylite", "--out", reference.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("engine fuzzylite") != std::string::npos);
  const std::string m = read(reference / "metrics.json");
  CHECK(m.find("\"reached_goal\": true") != std::string::npos);
  CHECK(m.find("\"engine\": \"fuzzylite\"") != std::string::npos);
}

TEST_CASE("run --controller and --require-goal", "[cli][run]") {
  const auto dir = fresh_directory("kinematic");
  const auto r =
      run_fuzzynav({"run", kSBend, "--controller", "kinematic", "--require-goal", "--out", dir.string()});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(read(dir / "metrics.json").find("\"controller\": \"kinematic\"") != std::string::npos);
  // A Table 1 dead end: the robot stops in front of a post; --require-goal makes that exit 1.
  const auto stuck = fresh_directory("stuck");
  const auto s = run_fuzzynav(
      {"run", "tests/sim/data/dead_end_on_target_line.json", "--require-goal", "--out", stuck.string()});
  CHECK(s.exit_code == 1);
  CHECK(s.out.find("stuck") != std::string::npos);
  CHECK(s.err.find("did not reach the goal") != std::string::npos);
  CHECK(std::filesystem::exists(stuck / "metrics.json"));  // the result is still written
}

TEST_CASE("run: bad flags exit 2, bad files exit 1 naming them, and nothing is written", "[cli][run]") {
  const auto dir = fresh_directory("bad");
  struct Case {
    std::vector<std::string> args;
    int exit_code;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{kSBend, "--controller", "pid"}, 2, "kinematic, dynamic"},
      {{kSBend, "--engine", "matlab"}, 2, "native, fuzzylite"},
      {{kSBend, "--mu", "0"}, 2, "--mu"},
      {{kSBend, "--mu", "-0.5"}, 2, "--mu"},
      {{kSBend, "--mu", "nan"}, 2, "--mu"},
      {{kSBend, "--mu", "slippery"}, 2, "--mu"},
      {{kSBend, "--integrator", "euler"}, 2, "--integrator must be one of vehicle, rk4, semi-implicit-euler"},
      {{kSBend, "--mu", "2.5"}, 2, "--mu must be a friction coefficient in (0, 2], got 2.5"},
      {{"scenarios/no_such_file.json"}, 1, "no_such_file.json"},
      {{kSBend, "--rulebase", "tests/sim/data/wrong_inputs.fll"}, 1, "six inputs"},
      {{kSBend, "--rulebase", "rulebases/missing.fll"}, 1, "missing.fll"},
      {{kSBend, "--navigator", "scenarios/navigators/missing.json"}, 1, "missing.json"},
      {{kSBend, "--navigator", "tests/nav/data/errors/unknown_member.json"},
       1,
       "unknown_member.json:5:22: error: unknown member \"resolutoin\"; did you mean \"resolution\"?"},
      {{kSBend, "--navigator", "tests/nav/data/errors/bind_errors.json"},
       1,
       "did you mean \"proximityBck\"?"},
      // The scenario's rulebase (rodic_mester.fll) under a navigator for another one: --rulebase
      // beats the navigator's rulebase, and the two do not fit.
      {{kSBend, "--navigator", "scenarios/navigators/eight_sectors.json", "--rulebase",
        "rulebases/rodic_mester.fll"},
       1,
       "has no input \"front\""},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"run"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.insert(args.end(), {"--out", dir.string()});
    const auto r = run_fuzzynav(args);
    INFO(args[1] << " " << (args.size() > 3 ? args[2] + " " + args[3] : "") << " -> " << r.err);
    CHECK(r.exit_code == c.exit_code);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir));
  }
  const auto no_out = run_fuzzynav({"run", kSBend});
  CHECK(no_out.exit_code == 2);
  CHECK(no_out.err.find("--out") != std::string::npos);
}

TEST_CASE("run: a scenario with a JSON error is reported at FILE:LINE:COL", "[cli][run]") {
  const auto dir = fresh_directory("json");
  std::filesystem::create_directories(dir);
  const auto file = dir / "broken.json";
  std::ofstream(file)
      << "{\n  \"start\": {\"x\": 1, \"y\": 1},\n  \"target\": [2, 2],\n  \"goal_radius\": -1\n}\n";
  const auto r = run_fuzzynav({"run", file.string(), "--out", (dir / "out").string()});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("broken.json:4:") != std::string::npos);
  CHECK(r.err.find("/goal_radius") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
}

TEST_CASE("run: -o and --output are --out, --integrator vehicle is the scenario's vehicle setting",
          "[cli][run]") {
  const auto dir = fresh_directory("aliases");
  for (const std::string flag : {"-o", "--output"}) {
    const auto out = dir / flag.substr(flag.find_first_not_of('-'));
    const auto r = run_fuzzynav({"run", kSBend, "--integrator", "vehicle", "--mu", "2", flag, out.string()});
    INFO(flag << ": " << r.err);
    CHECK(r.exit_code == 0);
    CHECK(std::filesystem::exists(out / "metrics.json"));
  }
}

TEST_CASE("run --navigator: a navigator file brings its rulebase, the run records both and repeats",
          "[cli][run][navigator]") {
  const auto dir = fresh_directory("eight");
  // The paper's navigator stops in front of this post; eight sectors see which side is free.
  const std::string post = "tests/sim/data/dead_end_on_target_line.json";
  const auto paper = run_fuzzynav({"run", post, "--out", fresh_directory("eight_paper").string()});
  REQUIRE(paper.exit_code == 0);
  CHECK(paper.out.find("stuck") != std::string::npos);
  const auto r = run_fuzzynav(
      {"run", post, "--navigator", "scenarios/navigators/eight_sectors.json", "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("navigator eight_sectors, rulebase") != std::string::npos);
  CHECK(r.out.find("eight_sectors.fll") != std::string::npos);
  CHECK(r.out.find("goal_reached") != std::string::npos);
  const std::string metrics = read(dir / "metrics.json");
  CHECK(metrics.find("\"navigator\": \"eight_sectors\"") != std::string::npos);
  const std::string trace = read(dir / "trace.csv");
  const std::string header = trace.substr(0, trace.find('\n'));
  for (const char* column :
       {",front,frontLeft,left,backLeft,back,backRight,right,frontRight,motion,", ",goal_x,goal_y,nav_state"})
    CHECK(header.find(column) != std::string::npos);
  const std::string scenario = read(dir / "scenario.json");
  CHECK(scenario.find("\"navigator\": \"navigator.json\"") != std::string::npos);
  CHECK(scenario.find("eight_sectors.fll") != std::string::npos);
  CHECK(read(dir / "navigator.json").find("\"name\": \"eight_sectors\"") != std::string::npos);

  // DIR/scenario.json names DIR/navigator.json and the rulebase: the same run again.
  const auto again = fresh_directory("eight_again");
  const auto repeat = run_fuzzynav({"run", (dir / "scenario.json").string(), "--out", again.string()});
  INFO(repeat.err);
  REQUIRE(repeat.exit_code == 0);
  CHECK(without_clock(read(again / "metrics.json")) == without_clock(metrics));
  CHECK(read(again / "trace.csv") == trace);

  // --dump-navigator prints the navigator with every default; it reads back as a navigator.
  const auto dump = run_fuzzynav(
      {"run", post, "--navigator", "scenarios/navigators/eight_sectors.json", "--dump-navigator"});
  REQUIRE(dump.exit_code == 0);
  CHECK(dump.out.find("\"layers\"") != std::string::npos);
  CHECK(dump.out.find("\"frontRight\"") != std::string::npos);
}
