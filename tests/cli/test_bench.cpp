// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav bench and bench-merge, run as a user runs them, on a three-world suite: the outputs,
// determinism across --jobs, shards merged = one full run, --resume after a kill, and the
// refusals.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cmath>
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

const std::string kSuite = "tests/cli/data/bench_tiny.json";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fuzzynav_test_bench_" + name);
  fs::remove_all(dir);
  return dir;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// runs.jsonl without the two wall-clock metrics, which differ from run to run.
std::vector<std::string> comparable_runs(const fs::path& dir) {
  std::vector<std::string> lines;
  for (const std::string& line : lines_of(slurp(dir / "runs.jsonl"))) {
    auto json = nlohmann::ordered_json::parse(line);
    fuzzynav::sim::strip_clock_fields(json);
    lines.push_back(json.dump());
  }
  return lines;
}

fuzzynav::test::RunResult bench(const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"bench", kSuite, "--out", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_fuzzynav(args);
}

}  // namespace

TEST_CASE("bench: writes runs, summaries and the report, the same on 1 and 2 threads", "[cli][bench]") {
  const fs::path one = scratch("jobs1"), two = scratch("jobs2");
  const auto a = bench(one, {"--jobs", "1"});
  REQUIRE(a.exit_code == 0);
  CHECK(a.out.find("bench: tiny, 12 runs (12 new)") == 0);
  CHECK(a.out.find("kinematic   0.75") != std::string::npos);
  // Not a terminal: plain progress lines, the last at 100 %.
  CHECK(a.err.find("bench: 12/12 runs (100%)") != std::string::npos);
  CHECK(a.err.find('\r') == std::string::npos);
  for (const char* file : {"runs.jsonl", "summary.json", "summary.md", "report.html", "bench.json"})
    CHECK(fs::exists(one / file));

  const std::vector<std::string> runs = comparable_runs(one);
  REQUIRE(runs.size() == 12);  // 3 worlds x 2 controllers x 2 mu (the suite's defaults)
  const auto first = nlohmann::json::parse(runs[0]);
  CHECK(first["world"] == "room/1");
  CHECK(first["controller"] == "kinematic");
  CHECK(first["mu"] == 0.75);
  CHECK(first["seed"] == 1);
  CHECK(first.contains("score"));
  CHECK(first.contains("trip_time_s"));
  CHECK(first.contains("energy_j"));

  const auto summary = nlohmann::json::parse(slurp(one / "summary.json"));
  CHECK(summary["runs"] == 12);
  REQUIRE(summary["configurations"].size() == 4);
  for (const auto& c : summary["configurations"])
    for (const char* field :
         {"success_rate", "collision_rate", "timeout_rate", "stuck_rate", "mean_score", "trip_time_s"})
      CHECK(c.contains(field));
  const std::string html = slurp(one / "report.html");
  CHECK(html.find("Success and score by difficulty") != std::string::npos);
  CHECK(html.find("Worst worlds") != std::string::npos);
  CHECK(html.find("<svg") != std::string::npos);
  CHECK(html.find("src=\"http") == std::string::npos);  // self-contained

  const auto b = bench(two, {"--jobs", "2"});
  REQUIRE(b.exit_code == 0);
  CHECK(comparable_runs(two) == runs);
  CHECK(slurp(two / "summary.json") == slurp(one / "summary.json"));
  CHECK(slurp(two / "summary.md") == slurp(one / "summary.md"));

  // Two shards merged are the full run.
  const fs::path s1 = scratch("shard1"), s2 = scratch("shard2"), merged = scratch("merged");
  const auto r1 = bench(s1, {"--shard", "1/2", "--jobs", "2"});
  const auto r2 = bench(s2, {"--shard", "2/2", "--jobs", "1"});
  REQUIRE(r1.exit_code == 0);
  REQUIRE(r2.exit_code == 0);
  const std::size_t n1 = comparable_runs(s1).size(), n2 = comparable_runs(s2).size();
  CHECK(n1 + n2 == 12);
  CHECK(n1 > 0);
  CHECK(n2 > 0);
  const auto m = run_fuzzynav({"bench-merge", s1.string(), s2.string(), "--out", merged.string()});
  REQUIRE(m.exit_code == 0);
  CHECK(m.out.find("bench-merge: 12 runs from 2 directories") == 0);
  CHECK(m.err.find("missing") == std::string::npos);
  CHECK(comparable_runs(merged) == runs);
  CHECK(slurp(merged / "summary.json") == slurp(one / "summary.json"));
  CHECK(slurp(merged / "summary.md") == slurp(one / "summary.md"));

  // A shard alone is flagged as incomplete.
  const fs::path half = scratch("half");
  const auto partial = run_fuzzynav({"bench-merge", s1.string(), "--out", half.string()});
  CHECK(partial.exit_code == 0);
  CHECK(partial.err.find("runs are missing") != std::string::npos);

  // Duplicates and conflicts are refused.
  const fs::path copy = scratch("copy"), refused = scratch("refused");
  fs::copy(s1, copy);
  const auto duplicate = run_fuzzynav({"bench-merge", s1.string(), copy.string(), "--out", refused.string()});
  CHECK(duplicate.exit_code == 1);
  CHECK(duplicate.err.find("a duplicate") != std::string::npos);
  std::string text = slurp(copy / "runs.jsonl");
  const std::size_t at = text.find("\"path_length_m\":");
  REQUIRE(at != std::string::npos);
  text.insert(at + std::string("\"path_length_m\":").size(), "1");
  {
    std::ofstream out(copy / "runs.jsonl", std::ios::binary | std::ios::trunc);
    out << text;
  }
  const auto conflict = run_fuzzynav({"bench-merge", s1.string(), copy.string(), "--out", refused.string()});
  CHECK(conflict.exit_code == 1);
  CHECK(conflict.err.find("conflicts with the one in") != std::string::npos);
  CHECK_FALSE(fs::exists(refused / "runs.jsonl"));

  // A shard made with another rulebase does not belong with the others.
  const fs::path other = scratch("other_rulebase");
  REQUIRE(bench(other, {"--shard", "2/2", "--rulebase", "rulebases/rodic_mester_as_printed.fll"}).exit_code ==
          0);
  const auto mixed = run_fuzzynav({"bench-merge", s1.string(), other.string(), "--out", refused.string()});
  CHECK(mixed.exit_code == 1);
  CHECK(mixed.err.find("another rulebase") != std::string::npos);
}

TEST_CASE("bench: --resume after a kill runs only what is missing and gives the same results",
          "[cli][bench]") {
  const fs::path full = scratch("resume_full"), cut = scratch("resume_cut");
  REQUIRE(bench(full, {"--controllers", "dynamic"}).exit_code == 0);
  const std::vector<std::string> runs = comparable_runs(full);
  REQUIRE(runs.size() == 6);
  // What a kill leaves: two whole lines and half of the third.
  fs::create_directories(cut);
  fs::copy_file(full / "bench.json", cut / "bench.json");
  const std::vector<std::string> lines = lines_of(slurp(full / "runs.jsonl"));
  {
    std::ofstream out(cut / "runs.jsonl", std::ios::binary);
    out << lines[0] << "\n" << lines[1] << "\n" << lines[2].substr(0, 100);
  }
  const auto again = bench(cut, {"--controllers", "dynamic"});
  CHECK(again.exit_code == 1);  // not without --resume
  CHECK(again.err.find("already exists: continue it with --resume") != std::string::npos);
  const auto resumed = bench(cut, {"--controllers", "dynamic", "--resume"});
  REQUIRE(resumed.exit_code == 0);
  CHECK(resumed.err.find("ignoring its truncated last line") != std::string::npos);
  CHECK(resumed.err.find("2 already done") != std::string::npos);
  CHECK(resumed.out.find("6 runs (4 new)") != std::string::npos);
  CHECK(comparable_runs(cut) == runs);
  CHECK(slurp(cut / "summary.json") == slurp(full / "summary.json"));
  // Resuming a finished bench runs nothing.
  const auto nothing = bench(cut, {"--controllers", "dynamic", "--resume"});
  CHECK(nothing.exit_code == 0);
  CHECK(nothing.out.find("6 runs (0 new)") != std::string::npos);
  // Resuming with other controllers is refused: the file holds runs that are not in the plan.
  const auto other = bench(cut, {"--controllers", "kinematic", "--resume"});
  CHECK(other.exit_code == 1);
  CHECK(other.err.find("is not a run of this bench") != std::string::npos);
}

TEST_CASE("bench: the shipped smoke suite runs (issue 9: done when it works)", "[cli][bench]") {
  const fs::path out = scratch("smoke");
  const auto r = run_fuzzynav({"bench", "scenarios/suites/smoke.json", "--out", out.string(), "--quiet"});
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("bench: smoke: 10 worlds") == 0);
  CHECK(r.err.find("runs (") == std::string::npos);  // --quiet: no progress lines
  CHECK(comparable_runs(out).size() == 40);          // 10 worlds x 2 controllers x 2 mu
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  CHECK(summary["suite"] == "smoke");
  CHECK(summary["configurations"].size() == 4);
}

TEST_CASE("bench: bad flags are usage errors, a bad suite names the line and column", "[cli][bench]") {
  const fs::path out = scratch("bad");
  for (const std::vector<std::string>& flags :
       std::vector<std::vector<std::string>>{{"--shard", "0/2"},
                                             {"--shard", "3/2"},
                                             {"--shard", "x"},
                                             {"--shard", "1/"},
                                             {"--controllers", "pid"},
                                             {"--mu", "0"},
                                             {"--mu", "0.5,0.5"},
                                             {"--engine", "matlab"},
                                             {"--mu", "2.5"},
                                             {"--integrator", "euler"},
                                             {"--jobs", "-1"},
                                             {"--worst", "-2"}}) {
    INFO(flags[0] << " " << flags[1]);
    const auto r = bench(out, flags);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("fuzzynav bench: error: ") == 0);
  }
  CHECK_FALSE(fs::exists(out));
  const fs::path suite = scratch("bad_suite_file");
  fs::create_directories(suite);
  {
    std::ofstream s(suite / "suite.json");
    s << "{\"groups\": [\n  {\"name\": \"m\", \"generator\": \"maze\", \"seeds\": [1], \"setings\": {}}]}\n";
  }
  const auto r = run_fuzzynav({"bench", (suite / "suite.json").string(), "--out", out.string(), "--rulebase",
                               "rulebases/rodic_mester.fll"});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("suite.json:2:52: error: unknown member \"setings\"; did you mean \"settings\"?") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(out));
  const auto missing = run_fuzzynav({"bench", "no_such_suite.json", "--out", out.string()});
  CHECK(missing.exit_code == 1);
  CHECK(missing.err.find("no_such_suite.json: error: cannot open the suite file") != std::string::npos);
  const auto merge = run_fuzzynav({"bench-merge", (suite).string(), "--out", out.string()});
  CHECK(merge.exit_code == 1);
  CHECK(merge.err.find("is not the output of fuzzynav bench") != std::string::npos);
}

// --integrator applies to every run, is kept in bench.json, and bench-merge rebuilds the same
// inputs from it (before, a merge of such runs found "not available as it was" and lost the
// completeness check and the report's traces).
TEST_CASE("bench: --integrator reaches every run and survives bench-merge", "[cli][bench]") {
  const fs::path euler = scratch("integrator_default"), rk4 = scratch("integrator_rk4"),
                 merged = scratch("integrator_merged");
  REQUIRE(bench(euler, {"--quiet"}).exit_code == 0);
  REQUIRE(bench(rk4, {"--integrator", "rk4", "--quiet"}).exit_code == 0);
  const auto manifest = nlohmann::json::parse(slurp(rk4 / "bench.json"));
  CHECK(manifest.at("integrator") == "rk4");
  CHECK(nlohmann::json::parse(slurp(euler / "bench.json")).at("integrator").is_null());

  const std::vector<std::string> default_runs = lines_of(slurp(euler / "runs.jsonl"));
  const std::vector<std::string> rk4_runs = lines_of(slurp(rk4 / "runs.jsonl"));
  REQUIRE(rk4_runs.size() == default_runs.size());
  int differing = 0;
  for (std::size_t i = 0; i < rk4_runs.size(); ++i) {
    const auto a = nlohmann::json::parse(default_runs[i]), b = nlohmann::json::parse(rk4_runs[i]);
    CHECK(b.at("integrator") == "rk4");
    CHECK(a.at("integrator") != "rk4");  // the tiny suite's worlds keep the vehicle's default
    // Another integrator gives other trajectories: the paths differ beyond rounding.
    if (std::abs(a.at("path_length_m").get<double>() - b.at("path_length_m").get<double>()) > 1e-9)
      ++differing;
  }
  CHECK(differing > 0);

  const auto m = run_fuzzynav({"bench-merge", rk4.string(), "--out", merged.string()});
  INFO(m.err);
  REQUIRE(m.exit_code == 0);
  CHECK(m.err.find("is not available as it was") == std::string::npos);
  CHECK(comparable_runs(merged) == comparable_runs(rk4));
  CHECK(nlohmann::json::parse(slurp(merged / "bench.json")).at("integrator") == "rk4");
}

// Issue 19, item 2: one writer per directory. A second bench into a directory that another
// process is writing exits 1 naming the holder (the lock file's line), before it runs anything;
// bench-merge refuses to read a directory still being written.
TEST_CASE("bench: a directory being written is locked, the second writer names the holder", "[cli][bench]") {
  const fs::path out = scratch("locked");
  fs::create_directories(out);
  const fs::path lock_file = out / ".fuzzynav-lock";
  const int fd = ::open(lock_file.c_str(), O_RDWR | O_CREAT, 0644);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
  const std::string holder = "pid 4242 on testhost (fuzzynav bench held-by-the-test, since now)\n";
  REQUIRE(::write(fd, holder.data(), holder.size()) == static_cast<ssize_t>(holder.size()));
  for (const bool resume : {false, true}) {
    std::vector<std::string> flags{"--quiet"};
    if (resume) flags.push_back("--resume");
    const auto r = bench(out, flags);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("is being written by pid 4242 on testhost (fuzzynav bench held-by-the-test") !=
          std::string::npos);
    CHECK_FALSE(fs::exists(out / "runs.jsonl"));
  }
  const auto merge = run_fuzzynav({"bench-merge", out.string(), "--out", scratch("locked_merge").string()});
  CHECK(merge.exit_code == 1);
  CHECK(merge.err.find("still being written by pid 4242") != std::string::npos);
  ::close(fd);  // released (as by a kill -9 of the holder): the next writer takes the lock over
  const auto after = bench(out, {"--quiet", "--controllers", "dynamic", "--mu", "0.75"});
  CHECK(after.exit_code == 0);
  CHECK_FALSE(fs::exists(lock_file));  // removed when the bench released it
  CHECK(comparable_runs(out).size() == 3);
}

// Issue 19, item 2: lines repeated by two writers that raced (before the lock) are accepted by
// --resume when they agree, wall-clock fields aside, and kept once; a disagreeing repeat is not.
TEST_CASE("bench: --resume keeps a repeated run once when its records agree", "[cli][bench]") {
  const fs::path out = scratch("duplicates");
  REQUIRE(bench(out, {"--quiet", "--controllers", "dynamic"}).exit_code == 0);
  const std::vector<std::string> runs = comparable_runs(out);
  const std::vector<std::string> lines = lines_of(slurp(out / "runs.jsonl"));
  REQUIRE(lines.size() == 6);
  auto repeat = nlohmann::ordered_json::parse(lines[2]);
  repeat["wall_time_s"] = 99.0;
  repeat["real_time_factor"] = 0.25;
  repeat["cpu_time_s"] = 98.0;
  {
    std::ofstream file(out / "runs.jsonl", std::ios::binary | std::ios::trunc);
    file << lines[0] << "\n" << lines[2] << "\n" << lines[1] << "\n" << repeat.dump() << "\n";
  }
  const auto resumed = bench(out, {"--quiet", "--controllers", "dynamic", "--resume"});
  INFO(resumed.err);
  REQUIRE(resumed.exit_code == 0);
  CHECK(resumed.err.find("1 line(s) repeat a run with the same results") != std::string::npos);
  CHECK(resumed.out.find("6 runs (3 new)") != std::string::npos);
  CHECK(comparable_runs(out) == runs);

  auto other = nlohmann::ordered_json::parse(lines[2]);
  other["energy_j"] = other["energy_j"].get<double>() + 1.0;
  {
    std::ofstream file(out / "runs.jsonl", std::ios::binary | std::ios::app);
    file << other.dump() << "\n";
  }
  const auto refused = bench(out, {"--quiet", "--controllers", "dynamic", "--resume"});
  CHECK(refused.exit_code == 1);
  CHECK(refused.err.find("is already on line 3 with other results") != std::string::npos);
}

// Issue 19, item 11: bench-merge checks each record against the plan of the bench that made it,
// as --resume does: a controller, a friction value or a world that the bench did not run, and a
// record whose score its metrics contradict, are refused with the record's directory.
TEST_CASE("bench: bench-merge refuses records that are not runs of the bench", "[cli][bench]") {
  const fs::path good = scratch("merge_plan_good");
  REQUIRE(bench(good, {"--quiet", "--controllers", "dynamic", "--mu", "0.75"}).exit_code == 0);
  const std::vector<std::string> lines = lines_of(slurp(good / "runs.jsonl"));
  REQUIRE(lines.size() == 3);
  struct Edit {
    const char* field;
    nlohmann::ordered_json value;
    const char* message;
  };
  const std::vector<Edit> edits{
      {"controller", "turbo", "controller 'turbo' is not among its controllers"},
      {"mu", 0.75000000001, "mu 0.75000000001 is not among its friction values"},
      {"world", "../../etc/passwd", "the suite has no world '../../etc/passwd'"},
      {"score", 0.4999, "has a score of 0.4999 where its trip time gives"},
      {"world_index", 7, "does not describe the suite's world"},
  };
  for (const Edit& edit : edits) {
    INFO(edit.field);
    const fs::path shard = scratch(std::string("merge_plan_") + edit.field);
    fs::create_directories(shard);
    fs::copy_file(good / "bench.json", shard / "bench.json");
    auto edited = nlohmann::ordered_json::parse(lines[0]);
    edited[edit.field] = edit.value;
    {
      std::ofstream file(shard / "runs.jsonl", std::ios::binary);
      file << edited.dump() << "\n" << lines[1] << "\n";
    }
    const fs::path merged = scratch(std::string("merge_plan_out_") + edit.field);
    const auto r = run_fuzzynav({"bench-merge", shard.string(), "--out", merged.string()});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("runs.jsonl: error: run ") != std::string::npos);
    CHECK(r.err.find(edit.message) != std::string::npos);
    CHECK_FALSE(fs::exists(merged / "runs.jsonl"));
  }
}

// Issue 18: --vehicle replaces the suite's vehicle in every run, is kept in bench.json, and
// bench-merge loads the same inputs again from it.
TEST_CASE("bench: --vehicle replaces the suite's vehicle and survives bench-merge", "[cli][bench]") {
  const fs::path own = scratch("vehicle_own"), heavy = scratch("vehicle_heavy"),
                 merged = scratch("vehicle_merged");
  const fs::path files = scratch("vehicle_files");
  fs::create_directories(files);
  auto vehicle = nlohmann::ordered_json::parse(slurp("scenarios/vehicles/robulab10.json"));
  vehicle["inertia"]["mass"]["value"] = 26.0;
  { std::ofstream(files / "heavy.json") << vehicle.dump(2); }
  REQUIRE(bench(own, {"--quiet", "--controllers", "dynamic", "--mu", "0.75"}).exit_code == 0);
  const auto r = bench(heavy, {"--quiet", "--controllers", "dynamic", "--mu", "0.75", "--vehicle",
                               (files / "heavy.json").string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto manifest = nlohmann::json::parse(slurp(heavy / "bench.json"));
  CHECK(manifest.at("vehicle_given") == true);
  CHECK(manifest.at("vehicle").get<std::string>().find("heavy.json") != std::string::npos);
  const std::vector<std::string> a = comparable_runs(own), b = comparable_runs(heavy);
  REQUIRE(a.size() == b.size());
  int differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto x = nlohmann::json::parse(a[i]), y = nlohmann::json::parse(b[i]);
    CHECK(x.at("fingerprint") != y.at("fingerprint"));  // another vehicle: other inputs
    differing += x.at("energy_j") != y.at("energy_j");
  }
  CHECK(differing > 0);  // a heavier robot needs more motor work
  const auto m = run_fuzzynav({"bench-merge", heavy.string(), "--out", merged.string()});
  INFO(m.err);
  REQUIRE(m.exit_code == 0);
  CHECK(m.err.find("is not available as it was") == std::string::npos);
  CHECK(comparable_runs(merged) == b);
}
