// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav bench-diff, run as a user runs it: the paper's rulebase against a variant with one
// rule added (issue 18's story: what the suite's success rate hides), diff.json's fields, the
// report's maps, and the refusals of directories that are not comparable.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) { return fuzzynav::test::fresh_directory("bench_diff", name); }

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const std::string kSuite = "tests/cli/data/bench_tiny.json";
const std::string kVariant = "tests/cli/data/rodic_mester_turn_when_blocked.fll";

// A bench of the tiny suite (3 worlds x 2 controllers x 2 mu) with the given flags.
fs::path bench(const std::string& name, std::vector<std::string> flags = {}) {
  const fs::path out = scratch(name);
  fs::remove(out);
  std::vector<std::string> args{"bench", kSuite, "--quiet", "-o", out.string()};
  args.insert(args.end(), flags.begin(), flags.end());
  const auto r = run_fuzzynav(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return out;
}

std::map<std::string, nlohmann::json> records_by_key(const fs::path& dir) {
  std::map<std::string, nlohmann::json> records;
  std::istringstream in(slurp(dir / "runs.jsonl"));
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line);
    records[j["world"].get<std::string>() + "|" + j["controller"].get<std::string>() + "|" + j["mu"].dump()] =
        j;
  }
  return records;
}

}  // namespace

TEST_CASE("bench-diff: the paper's rulebase against a variant lists the runs gained and lost",
          "[cli][bench-diff]") {
  const fs::path a = bench("paper"), b = bench("variant", {"--rulebase", kVariant});
  const fs::path out = scratch("diff");
  fs::remove(out);
  const auto r = run_fuzzynav({"bench-diff", a.string(), b.string(), "-o", out.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("bench-diff: tiny, 12 runs compared") == 0);
  const auto diff = nlohmann::json::parse(slurp(out / "diff.json"));
  CHECK(diff["kind"] == "bench");
  CHECK(diff["runs_compared"] == 12);
  REQUIRE(diff["configurations"].size() == 4);
  for (const auto& c : diff["configurations"])
    for (const char* field :
         {"success_rate", "collision_rate", "stuck_rate", "mean_score", "mean_trip_time_s"}) {
      INFO(field);
      REQUIRE(c.contains(field));
      for (const char* part : {"a", "b", "delta"}) CHECK(c[field].contains(part));
    }

  // The lists must be exactly the runs whose success differs, with both end reasons.
  const auto ra = records_by_key(a), rb = records_by_key(b);
  std::set<std::string> gained, lost;
  for (const auto& [key, x] : ra) {
    const auto& y = rb.at(key);
    if (!x["success"].get<bool>() && y["success"].get<bool>()) gained.insert(key);
    if (x["success"].get<bool>() && !y["success"].get<bool>()) lost.insert(key);
  }
  // The variant changes what the robot does in front of an obstacle: some run changes.
  REQUIRE(gained.size() + lost.size() > 0);
  for (const auto& [name, expected] : {std::pair{"gained", &gained}, std::pair{"lost", &lost}}) {
    std::set<std::string> listed;
    for (const auto& run : diff[name]) {
      for (const char* field : {"world", "controller", "mu", "end_reason_a", "end_reason_b"})
        CHECK(run.contains(field));
      const std::string key = run["world"].get<std::string>() + "|" + run["controller"].get<std::string>() +
                              "|" + run["mu"].dump();
      listed.insert(key);
      CHECK(run["end_reason_a"] == ra.at(key)["end_reason"]);
      CHECK(run["end_reason_b"] == rb.at(key)["end_reason"]);
    }
    CHECK(listed == *expected);
  }
  // The deltas are B - A over the runs of each configuration.
  const auto& first = diff["configurations"][0];
  int successes_a = 0, successes_b = 0;
  for (const auto& [key, x] : ra)
    if (x["controller"] == first["controller"] && x["mu"] == first["mu"]) {
      successes_a += x["success"].get<bool>();
      successes_b += rb.at(key)["success"].get<bool>();
    }
  CHECK(first["successes"]["a"] == successes_a);
  CHECK(first["successes"]["delta"] == successes_b - successes_a);
  // Every world that changed gets a map with both runs' traces.
  const std::string html = slurp(out / "report.html");
  CHECK(html.find("Worlds that changed") != std::string::npos);
  CHECK(html.find("A solid, B dashed") != std::string::npos);
  CHECK(r.out.find("(0 drawn)") == std::string::npos);

  // A directory compared with itself has no change.
  const fs::path same = scratch("same");
  fs::remove(same);
  const fs::path copy = scratch("copy");
  fs::remove(copy);
  fs::copy(a, copy);
  const auto s = run_fuzzynav({"bench-diff", a.string(), copy.string(), "-o", same.string()});
  REQUIRE(s.exit_code == 0);
  const auto nothing = nlohmann::json::parse(slurp(same / "diff.json"));
  CHECK(nothing["gained"].empty());
  CHECK(nothing["lost"].empty());
  CHECK(nothing["configurations"][0]["success_rate"]["delta"] == 0.0);
}

TEST_CASE("bench-diff: directories that are not comparable are refused, saying why", "[cli][bench-diff]") {
  const fs::path a = bench("refuse_a", {"--controllers", "dynamic", "--mu", "0.75"});
  const fs::path out = scratch("refused");
  fs::remove(out);
  const auto run = [&](const fs::path& x, const fs::path& y) {
    return run_fuzzynav({"bench-diff", x.string(), y.string(), "-o", out.string()});
  };
  // Another suite.
  const fs::path smoke = scratch("smoke");
  fs::remove(smoke);
  REQUIRE(run_fuzzynav({"bench", "scenarios/suites/smoke.json", "--controllers", "dynamic", "--mu", "0.75",
                        "--quiet", "-o", smoke.string()})
              .exit_code == 0);
  auto r = run(a, smoke);
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("are not comparable: they were made from different suites") != std::string::npos);
  CHECK(r.err.find("A is suite tiny") != std::string::npos);
  // No run in common: other controllers.
  const fs::path kinematic = bench("refuse_kinematic", {"--controllers", "kinematic", "--mu", "0.75"});
  r = run(a, kinematic);
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("they have no run in common") != std::string::npos);
  // A bench and a sweep.
  const fs::path sweep = scratch("sweep");
  fs::remove(sweep);
  REQUIRE(run_fuzzynav({"sweep", "scenarios/paper_s_bend_low_mu.json", "--set", "/sensors/range=2", "--quiet",
                        "-o", sweep.string()})
              .exit_code == 0);
  r = run(a, sweep);
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("one is a bench and the other a sweep") != std::string::npos);
  // Not an experiment's output.
  r = run(a, fs::path("scenarios"));
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("is not the output of fuzzynav bench or fuzzynav sweep") != std::string::npos);
  // Still being written.
  const fs::path busy = bench("refuse_busy", {"--controllers", "dynamic", "--mu", "0.75"});
  const int fd = ::open((busy / ".fuzzynav-lock").c_str(), O_RDWR | O_CREAT, 0644);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
  r = run(a, busy);
  ::close(fd);
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("still being written by") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
  // The same directory twice, or --out one of them: usage errors.
  r = run(a, a);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("are the same directory") != std::string::npos);
  r = run_fuzzynav({"bench-diff", a.string(), busy.string(), "-o", a.string()});
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--out must not be one of the compared directories") != std::string::npos);
}

TEST_CASE("bench-diff: two sweeps of the same grid with other inputs", "[cli][bench-diff]") {
  const auto sweep = [&](const std::string& name, std::vector<std::string> flags) {
    const fs::path out = scratch(name);
    fs::remove(out);
    std::vector<std::string> args{
        "sweep",     "scenarios/paper_s_bend_low_mu.json", "--set", "/sensors/range=2,1", "--quiet", "-o",
        out.string()};
    args.insert(args.end(), flags.begin(), flags.end());
    const auto r = run_fuzzynav(args);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return out;
  };
  const fs::path a = sweep("sweep_a", {}), b = sweep("sweep_b", {"--rulebase", kVariant});
  const fs::path out = scratch("sweep_diff");
  fs::remove(out);
  const auto r = run_fuzzynav({"bench-diff", a.string(), b.string(), "-o", out.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto diff = nlohmann::json::parse(slurp(out / "diff.json"));
  CHECK(diff["kind"] == "sweep");
  CHECK(diff["runs_compared"] == 4);
  // Another grid is another sweep.
  const fs::path grid = scratch("sweep_grid");
  fs::remove(grid);
  REQUIRE(run_fuzzynav({"sweep", "scenarios/paper_s_bend_low_mu.json", "--set", "/sensors/range=2,1.5",
                        "--quiet", "-o", grid.string()})
              .exit_code == 0);
  const auto refused =
      run_fuzzynav({"bench-diff", a.string(), grid.string(), "-o", scratch("sweep_refused").string()});
  CHECK(refused.exit_code == 1);
  CHECK(refused.err.find("they were made from different sweeps") != std::string::npos);
}
