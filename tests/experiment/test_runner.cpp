// SPDX-License-Identifier: GPL-3.0-or-later
// The experiment runner: the BARN score, shards, the runs.jsonl records (append, read back, cut-off
// last line), the summaries, and runs that give the same metrics whatever the thread count.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "dsl/rulebase.hpp"
#include "experiment/runner.hpp"
#include "experiment/summary.hpp"
#include "sim/run_output.hpp"

using namespace fuzzynav::sim;
using namespace fuzzynav::experiment;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fuzzynav_test_runner_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The paper's rulebase, the Table A1 vehicle and the native engine, shared by the runs.
struct Shared {
  fuzzynav::fuzzy::EngineModel model;
  std::unique_ptr<fuzzynav::fuzzy::Evaluator> navigator;
  fuzzynav::nav::Navigator navigation;
  fuzzynav::vehicle::Params vehicle = fuzzynav::vehicle::table_a1();
  BatchContext context;

  Shared() {
    auto loaded =
        fuzzynav::dsl::load_rulebase(fs::path(FUZZYNAV_SOURCE_DIR) / "rulebases" / "rodic_mester.fll");
    REQUIRE(loaded.model);
    model = std::move(*loaded.model);
    navigator = fuzzynav::fuzzy::make_evaluator("native", model);
    fuzzynav::nav::NavigatorBind bound =
        fuzzynav::nav::bind_navigator(fuzzynav::nav::paper_navigator(), model, "rodic_mester.fll");
    REQUIRE(bound.navigator);
    navigation = std::move(*bound.navigator);
    context.vehicle = &vehicle;
    context.navigator = navigator.get();
    context.navigation = &navigation;
    context.fingerprint_inputs = "test";
  }
};

// Small worlds with short time limits (a few seconds of simulated time each).
std::vector<SuiteWorld> small_worlds() {
  const SuiteLoad load = parse_suite(R"({"groups": [
    {"name": "room", "generator": "room", "difficulty": "easy",
     "settings": {"width": 6, "height": 4, "count": 2, "time_limit": 15}, "seeds": [1, 2]},
    {"name": "maze", "generator": "maze", "difficulty": "hard",
     "settings": {"rows": 2, "cols": 2, "time_limit": 15}, "seeds": [3]}]})",
                                     "test.json");
  REQUIRE(load.suite);
  SuiteWorlds worlds = expand_suite(*load.suite, Footprint{}, 2);
  REQUIRE(worlds.diagnostics.empty());
  return std::move(worlds.worlds);
}

RunRecord record(std::string world, std::size_t index, std::string controller, double mu, bool success,
                 double score, std::string end_reason, std::optional<double> trip = std::nullopt,
                 std::string difficulty = "easy") {
  RunRecord r;
  r.world = std::move(world);
  r.world_index = index;
  r.controller = std::move(controller);
  r.mu = mu;
  r.success = success;
  r.reached_goal = success || end_reason == "goal_reached";
  r.score = score;
  r.end_reason = std::move(end_reason);
  r.trip_time_s = trip;
  r.difficulty = std::move(difficulty);
  r.generator = "maze";
  return r;
}

}  // namespace

TEST_CASE("runner: the BARN score", "[runner]") {
  // t_opt = 10 s: a trip of up to 20 s scores 10 / 20; 40 s scores 10 / 40; beyond 80 s the clip
  // stops and the score is 10 / 80.
  CHECK(barn_score(true, 12.0, 10.0) == 0.5);
  CHECK(barn_score(true, 20.0, 10.0) == 0.5);
  CHECK(barn_score(true, 40.0, 10.0) == 0.25);
  CHECK(barn_score(true, 80.0, 10.0) == 0.125);
  CHECK(barn_score(true, 200.0, 10.0) == 0.125);
  CHECK(barn_score(false, 12.0, 10.0) == 0.0);
  CHECK(barn_score(true, 1.0, 0.0) == 0.5);

  Metrics m;
  m.reached_goal = true;
  m.end_reason = EndReason::GoalReached;
  CHECK(run_success(m));
  m.collisions = 1;
  CHECK_FALSE(run_success(m));
  m.collisions = 0;
  m.reached_goal = false;
  m.end_reason = EndReason::Stuck;
  CHECK_FALSE(run_success(m));
}

TEST_CASE("runner: FNV-1a and the shards", "[runner]") {
  // The published FNV-1a 64 test vectors (Fowler, Noll, Vo): "" and "a".
  CHECK(fnv1a64("") == 0xcbf29ce484222325ULL);
  CHECK(fnv1a64("a") == 0xaf63dc4c8601ec8cULL);
  CHECK(mu_text(0.75) == "0.75");
  CHECK(mu_text(0.1 + 0.2) == "0.30000000000000004");
  CHECK(run_key("maze/3", "dynamic", 0.45) == "maze/3|dynamic|0.45");
  // Every run is in exactly one of N shards, and the shards are of similar size.
  std::vector<std::string> keys;
  for (int w = 0; w < 200; ++w)
    for (const char* c : {"kinematic", "dynamic"})
      for (double mu : {0.75, 0.45}) keys.push_back(run_key("world/" + std::to_string(w), c, mu));
  for (unsigned n : {1u, 2u, 3u, 7u}) {
    std::vector<int> sizes(n, 0);
    for (const std::string& key : keys) {
      int owners = 0;
      for (unsigned k = 1; k <= n; ++k)
        if (in_shard(key, k, n)) {
          ++owners;
          ++sizes[k - 1];
        }
      CHECK(owners == 1);
    }
    // 800 runs: a shard's share is binomial, sd sqrt(800 p (1 - p)) <= 14; 5 sd of slack.
    for (int size : sizes) CHECK(std::abs(size - 800.0 / n) < 5 * 14.2);
  }
}

TEST_CASE("runner: runs give the same metrics on 1 or 3 threads and run alone", "[runner]") {
  const Shared shared;
  const std::vector<SuiteWorld> worlds = small_worlds();
  const std::vector<ControllerKind> controllers{ControllerKind::Kinematic, ControllerKind::Dynamic};
  const std::vector<double> mu{0.75, 0.45};
  const std::vector<BatchRun> runs = plan_runs(worlds, controllers, mu);
  REQUIRE(runs.size() == 12);
  CHECK(runs[5].key == "room/2|kinematic|0.45");

  auto lines_on = [&](unsigned threads) {
    std::vector<std::string> lines(runs.size());
    std::vector<std::size_t> order;
    run_batch(worlds, runs, shared.context, threads, [&](std::size_t i, const RunResult& result) {
      auto json = nlohmann::ordered_json::parse(
          run_record_line(worlds[runs[i].world], runs[i], result.metrics, shared.context));
      strip_clock_fields(json);
      lines[i] = json.dump();
      order.push_back(i);
    });
    CHECK(order.size() == runs.size());
    return lines;
  };
  const std::vector<std::string> one = lines_on(1);
  const std::vector<std::string> three = lines_on(3);
  CHECK(one == three);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    auto json = nlohmann::ordered_json::parse(
        run_record_line(worlds[runs[i].world], runs[i],
                        run_one(worlds[runs[i].world], runs[i], shared.context).metrics, shared.context));
    strip_clock_fields(json);
    CHECK(json.dump() == one[i]);
  }
  // The record holds the run's identity, its score and every metric.
  const auto json = nlohmann::json::parse(one[5]);
  CHECK(json["world"] == "room/2");
  CHECK(json["controller"] == "kinematic");
  CHECK(json["mu"] == 0.45);
  CHECK(json["seed"] == 2);
  CHECK(json["difficulty"] == "easy");
  for (const char* metric : {"reached_goal", "end_reason", "trip_time_s", "path_length_m", "collisions",
                             "min_clearance_m", "rms_jerk", "energy_j", "sim_time_s", "score", "t_opt_s"})
    CHECK(json.contains(metric));
  const double t_opt = json["optimal_path_length_m"].get<double>() / kNominalSpeed;
  CHECK(json["t_opt_s"].get<double>() == Approx(t_opt).epsilon(1e-12));
  if (json["success"].get<bool>())
    CHECK(json["score"].get<double>() ==
          Approx(t_opt / std::clamp(json["trip_time_s"].get<double>(), 2 * t_opt, 8 * t_opt)).epsilon(1e-12));
  else
    CHECK(json["score"].get<double>() == 0.0);
}

TEST_CASE("runner: a run that cannot start stops the batch with its error", "[runner]") {
  Shared shared;
  std::vector<SuiteWorld> worlds = small_worlds();
  worlds[1].scenario.timing.navigation_period = 0.0105;  // not a whole number of 1 ms steps
  const std::vector<ControllerKind> controllers{ControllerKind::Dynamic};
  const std::vector<double> mu{0.75};
  const std::vector<BatchRun> runs = plan_runs(worlds, controllers, mu);
  int done = 0;
  CHECK_THROWS_AS(run_batch(worlds, runs, shared.context, 2, [&](std::size_t, const RunResult&) { ++done; }),
                  std::invalid_argument);
  CHECK(done <= 2);
}

TEST_CASE("runner: records read back, a cut-off last line is detected and dropped", "[runner]") {
  const Shared shared;
  const std::vector<SuiteWorld> worlds = small_worlds();
  const std::vector<ControllerKind> controllers{ControllerKind::Dynamic};
  const std::vector<double> mu{0.75};
  const std::vector<BatchRun> runs = plan_runs(worlds, controllers, mu);
  const fs::path file = scratch("records") / "runs.jsonl";
  std::vector<std::string> lines;
  for (const BatchRun& run : runs)
    lines.push_back(run_record_line(worlds[run.world], run,
                                    run_one(worlds[run.world], run, shared.context).metrics, shared.context));
  {
    RunsAppender appender(file);
    appender.append(lines[0]);
    appender.append(lines[1]);
  }
  RunsFile read = read_runs(file);
  CHECK(read.diagnostics.empty());
  CHECK_FALSE(read.truncated_tail);
  REQUIRE(read.records.size() == 2);
  CHECK(read.records[1].key() == runs[1].key);
  CHECK(read.records[1].line == lines[1]);
  CHECK(read.records[1].fingerprint == run_fingerprint(worlds[1], runs[1], shared.context));

  // A kill in the middle of a write leaves part of a line.
  const std::uintmax_t whole = fs::file_size(file);
  {
    std::ofstream out(file, std::ios::app | std::ios::binary);
    out << lines[2].substr(0, lines[2].size() / 2);
  }
  read = read_runs(file);
  CHECK(read.diagnostics.empty());
  CHECK(read.truncated_tail);
  CHECK(read.complete_bytes == whole);
  CHECK(read.records.size() == 2);
  {
    RunsAppender appender(file, read.complete_bytes);  // cuts the partial line off
    appender.append(lines[2]);
  }
  read = read_runs(file);
  CHECK_FALSE(read.truncated_tail);
  CHECK(read.records.size() == 3);

  // A run listed twice with the same results (wall-clock fields aside) is kept once (issue 19:
  // two writers that raced before the directory was locked).
  {
    auto again = nlohmann::ordered_json::parse(lines[0]);
    again["wall_time_s"] = 123.0;
    again["real_time_factor"] = 0.5;
    std::ofstream out(file, std::ios::app | std::ios::binary);
    out << again.dump() << "\n";
  }
  read = read_runs(file);
  CHECK(read.diagnostics.empty());
  CHECK(read.duplicates == 1);
  CHECK(read.records.size() == 3);
  CHECK(read.records[0].line == lines[0]);  // the first one is kept

  // A complete line that is not a record, and a run listed twice with other results, are errors
  // with their line.
  {
    auto other = nlohmann::ordered_json::parse(lines[0]);
    other["path_length_m"] = other["path_length_m"].get<double>() + 1.0;
    std::ofstream out(file, std::ios::app | std::ios::binary);
    out << "{\"world\": 3}\n" << other.dump() << "\n";
  }
  read = read_runs(file);
  REQUIRE(read.diagnostics.size() == 2);
  CHECK(read.diagnostics[0].line == 5);
  CHECK(read.diagnostics[0].message == "not a run record: \"world\" must be a string");
  CHECK(read.diagnostics[1].line == 6);
  CHECK(read.diagnostics[1].message == "run " + runs[0].key + " is already on line 1 with other results");
  CHECK(read_runs(scratch("none") / "runs.jsonl").records.empty());
}

TEST_CASE("runner: each runs.jsonl line is refused beyond the JSON depth limit before parsing", "[runner]") {
  std::string reason;
  // 1 (the record) + 63 arrays = 64 levels, the limit: parsed, then not a record.
  CHECK_FALSE(parse_run_record("{\"world\": " + std::string(63, '[') + std::string(63, ']') + "}", reason));
  CHECK(reason == "not a run record: \"world\" must be a string");
  for (const std::size_t depth : {64u, 100'000u}) {
    CHECK_FALSE(
        parse_run_record("{\"world\": " + std::string(depth, '[') + std::string(depth, ']') + "}", reason));
    CHECK(reason == "JSON nested deeper than 64 levels (the limit)");
  }
  CHECK_FALSE(parse_run_record("{\"world\": 1e400}", reason));
  CHECK(reason == "invalid JSON: number overflow parsing '1e400' (beyond the range of a double)");
}

TEST_CASE("runner: summaries count the outcomes and do not depend on the record order", "[runner]") {
  std::vector<RunRecord> records{
      record("a", 0, "dynamic", 0.75, true, 0.5, "goal_reached", 10.0),
      record("a", 0, "kinematic", 0.75, true, 0.25, "goal_reached", 20.0),
      record("b", 1, "dynamic", 0.75, false, 0.0, "stuck", std::nullopt, "hard"),
      record("b", 1, "kinematic", 0.75, false, 0.0, "time_limit", std::nullopt, "hard"),
      record("c", 2, "dynamic", 0.75, false, 0.0, "goal_reached", 30.0, "hard"),  // reached with a collision
      record("c", 2, "kinematic", 0.75, false, 0.0, "diverged", std::nullopt, "hard"),
  };
  records[4].collisions = 2;
  std::vector<RunRecord> sorted = records;
  sort_records(sorted);
  const SummaryInfo info{"test", 1.24};
  const std::string json = summary_json(sorted, info);
  std::vector<RunRecord> shuffled = records;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(7));
  sort_records(shuffled);
  CHECK(summary_json(shuffled, info) == json);
  CHECK(summary_markdown(shuffled, info) == summary_markdown(sorted, info));

  const auto summary = nlohmann::json::parse(json);
  CHECK(summary["runs"] == 6);
  CHECK(summary["worlds"] == 3);
  REQUIRE(summary["configurations"].size() == 2);
  const auto& kinematic = summary["configurations"][0];
  CHECK(kinematic["controller"] == "kinematic");
  CHECK(kinematic["success_rate"] == Approx(1.0 / 3).margin(1e-6));  // rounded to 6 decimals
  CHECK(kinematic["timeout_rate"] == Approx(1.0 / 3).margin(1e-6));
  CHECK(kinematic["diverged_rate"] == Approx(1.0 / 3).margin(1e-6));
  CHECK(kinematic["mean_score"] == Approx(0.25 / 3).margin(1e-6));
  const auto& dynamic = summary["configurations"][1];
  CHECK(dynamic["collision_rate"] == Approx(1.0 / 3).margin(1e-6));
  CHECK(dynamic["stuck_rate"] == Approx(1.0 / 3).margin(1e-6));
  CHECK(dynamic["unreachable_rate"] == 0.0);
  CHECK(dynamic["goal_rate"] == Approx(2.0 / 3).margin(1e-6));
  // Trip times of the runs that reached the goal: 10 and 30 s.
  CHECK(dynamic["trip_time_s"]["count"] == 2);
  CHECK(dynamic["trip_time_s"]["mean"] == 20.0);
  CHECK(dynamic["trip_time_s"]["median"] == 20.0);
  CHECK(dynamic["trip_time_s"]["std"] == Approx(std::sqrt(200.0)).margin(1e-6));
  CHECK(dynamic["by_difficulty"][1]["difficulty"] == "hard");
  CHECK(dynamic["by_difficulty"][1]["runs"] == 2);
  CHECK(summary["worst_worlds"][0]["world"] == "b");  // score 0 and no success, like c: suite order
  CHECK(summary["worst_worlds"][1]["world"] == "c");
  CHECK(summary["worst_worlds"][2]["world"] == "a");
  const std::string md = summary_markdown(sorted, info);
  CHECK(md.find("| dynamic | 0.75 | 3 | 33 % | 33 % | 0 % | 33 % | 0 % | 0 % | 0.167 | 20.0 | 20.0 | 28.0 | "
                "30.0 |") != std::string::npos);
}

TEST_CASE("runner: a run that ended unreachable counts in unreachable_rate, not as stuck", "[runner]") {
  Tally tally;
  RunRecord unreachable;
  unreachable.end_reason = "unreachable";
  RunRecord stuck;
  stuck.end_reason = "stuck";
  tally.add(unreachable);
  tally.add(stuck);
  CHECK(tally.unreachable == 1);
  CHECK(tally.stuck == 1);
  CHECK(tally.rate(tally.unreachable) == 0.5);
}
