// SPDX-License-Identifier: GPL-3.0-or-later
// Determinism (issue 10): the same inputs and seeds give byte-identical trace.csv, scenario.json
// and metrics.json (the wall-clock fields aside) from separate processes, and a different seed
// gives a different trace (so the comparison can fail).
//
// Across `--jobs` values and shards, `fuzzynav bench` is checked in tests/cli/test_bench.cpp
// (runs.jsonl of --jobs 1 and --jobs 2, and two merged shards, give the same records).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run.hpp"

namespace fs = std::filesystem;
using fuzzynav::test::run_fuzzynav;
using fuzzynav::test::RunResult;
using fuzzynav::test::source_dir;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

fs::path fresh_directory(const std::string& name) {
  return fuzzynav::test::fresh_directory("determinism", name);
}

// The clock metrics (sim::is_wall_clock_metric): the only fields allowed to differ. Listed here
// rather than taken from sim, so that a metric silently added to that list is noticed here.
const std::vector<std::string> kWallClock = {"wall_time_s", "real_time_factor", "cpu_time_s"};

nlohmann::json without_wall_clock(nlohmann::json metrics) {
  for (const std::string& key : kWallClock) {
    REQUIRE(metrics.contains(key));
    metrics.erase(key);
  }
  return metrics;
}

// A scenario with noise on every sensor and on the localisation, so the seeds matter, and its
// vehicle and rulebase named by absolute paths (the file lives in a temporary folder).
fs::path noisy_scenario(const fs::path& dir, std::uint64_t sensor_seed) {
  std::ifstream in(source_dir() + "/scenarios/paper_s_bend_low_mu.json");
  nlohmann::json s = nlohmann::json::parse(in);
  s["vehicle"] = source_dir() + "/scenarios/vehicles/robulab10.json";
  s["rulebase"] = source_dir() + "/rulebases/rodic_mester.fll";
  s["sensors"] = {{"noise_sigma", 0.03}, {"seed", sensor_seed}};
  s["localisation"] = {{"position_sigma", 0.01}, {"heading_sigma", 0.01}, {"speed_sigma", 0.02}, {"seed", 7}};
  s["timing"]["time_limit"] = 20.0;
  const fs::path file = dir / ("noisy_" + std::to_string(sensor_seed) + ".json");
  std::ofstream(file) << s.dump(2);
  return file;
}

}  // namespace

TEST_CASE("determinism: two runs of the same scenario and seeds write the same bytes", "[cli][determinism]") {
  const fs::path dir = fresh_directory("run");
  const fs::path scenario = noisy_scenario(dir, 11);
  for (const std::string controller : {"dynamic", "kinematic"}) {
    INFO(controller);
    std::vector<fs::path> outs;
    for (int i = 0; i < 2; ++i) {
      outs.push_back(dir / (controller + "_" + std::to_string(i)));
      const RunResult r =
          run_fuzzynav({"run", scenario.string(), "--controller", controller, "--out", outs.back().string()});
      INFO(r.err);
      REQUIRE(r.exit_code == 0);
    }
    const std::string trace = read_text(outs[0] / "trace.csv");
    CHECK(trace.size() > 10000);  // a real trace, not an empty file
    CHECK(read_text(outs[1] / "trace.csv") == trace);
    CHECK(read_text(outs[1] / "scenario.json") == read_text(outs[0] / "scenario.json"));
    const auto first = nlohmann::json::parse(read_text(outs[0] / "metrics.json"));
    const auto second = nlohmann::json::parse(read_text(outs[1] / "metrics.json"));
    CHECK(without_wall_clock(second).dump() == without_wall_clock(first).dump());
  }
}

TEST_CASE("determinism: another sensor seed gives another trace (the seeds are used)", "[cli][determinism]") {
  const fs::path dir = fresh_directory("seed");
  const RunResult a = run_fuzzynav({"run", noisy_scenario(dir, 11).string(), "--out", (dir / "a").string()});
  const RunResult b = run_fuzzynav({"run", noisy_scenario(dir, 12).string(), "--out", (dir / "b").string()});
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  CHECK(read_text(dir / "a" / "trace.csv") != read_text(dir / "b" / "trace.csv"));
}

TEST_CASE("determinism: compare writes the same comparison twice (wall clock aside)", "[cli][determinism]") {
  const fs::path dir = fresh_directory("compare");
  const fs::path scenario = noisy_scenario(dir, 3);
  std::vector<nlohmann::json> comparisons;
  for (int i = 0; i < 2; ++i) {
    const fs::path out = dir / ("out_" + std::to_string(i));
    const RunResult r = run_fuzzynav({"compare", scenario.string(), "--out", out.string()});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    nlohmann::json c = nlohmann::json::parse(read_text(out / "comparison.json"));
    for (const std::string controller : {"kinematic", "dynamic"}) {
      REQUIRE(c.contains(controller));
      c[controller] = without_wall_clock(c[controller]);
      CHECK(read_text(out / controller / "trace.csv") == read_text(dir / "out_0" / controller / "trace.csv"));
    }
    comparisons.push_back(c);
  }
  CHECK(comparisons[1].dump() == comparisons[0].dump());
}
