// SPDX-License-Identifier: GPL-3.0-or-later
// The bench as a library: a suite planned once and run in memory (what tune does with each
// candidate) gives the records `bench` writes; the output directory's lock.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "experiment/bench.hpp"
#include "experiment/directory.hpp"
#include "experiment/summary.hpp"
#include "fuzzy_engine/engine.hpp"

using namespace fuzzynav::experiment;
namespace fs = std::filesystem;

namespace {

const std::string kSuite = FUZZYNAV_SOURCE_DIR "/tests/cli/data/bench_tiny.json";

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("fuzzynav_test_experiment_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

std::vector<std::string> comparable(const std::vector<RunRecord>& records) {
  std::vector<std::string> lines;
  for (const RunRecord& r : records) lines.push_back(comparable_record(r.line));
  return lines;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("experiment: a suite run in memory gives bench's records, on any number of threads", "[bench]") {
  std::ostringstream err;
  const std::unique_ptr<BenchInputs> inputs = load_bench_inputs(kSuite, {}, err);
  INFO(err.str());
  REQUIRE(inputs);
  const std::optional<BenchPlan> plan = plan_bench(*inputs, {"dynamic"}, {0.75}, 1, 1, 2, err);
  REQUIRE(plan);
  REQUIRE(plan->runs.size() == 3);
  std::size_t progress = 0;
  const std::vector<RunRecord> one =
      run_records(plan->worlds, plan->runs, inputs->context, 1, [&](const RunRecord&) { ++progress; });
  CHECK(progress == 3);
  const std::vector<RunRecord> two = run_records(plan->worlds, plan->runs, inputs->context, 2);
  CHECK(comparable(one) == comparable(two));

  // A navigator built in memory from the same model (as tune builds each candidate) with the
  // fingerprint of the same file text: the same records, fingerprints included.
  const auto evaluator = fuzzynav::fuzzy::make_evaluator("native", *inputs->rulebase.model);
  const BatchContext context =
      make_context(inputs->vehicle, *evaluator, *inputs->context.navigation,
                   fuzzynav::sim::EngineKind::Native, inputs->suite.nominal_speed,
                   fingerprint_inputs(slurp(inputs->rulebase.path), inputs->vehicle,
                                      fuzzynav::sim::EngineKind::Native, *inputs->context.navigation));
  const std::vector<RunRecord> in_memory = run_records(plan->worlds, plan->runs, context, 2);
  CHECK(comparable(in_memory) == comparable(one));

  // The bench into a directory writes the same records.
  BenchRequest request;
  request.suite = kSuite;
  request.controllers = {"dynamic"};
  request.mu = {0.75};
  request.jobs = 2;
  request.out = scratch("bench");
  request.quiet = true;
  const std::optional<BenchOutcome> outcome = run_bench(request, err);
  REQUIRE(outcome);
  CHECK(outcome->new_runs == 3);
  CHECK(comparable(outcome->records) == comparable(one));
  const RunsFile written = read_runs(request.out / "runs.jsonl");
  CHECK(comparable(written.records) == comparable(one));
  // The numbers tune scores a candidate by.
  const std::vector<ConfigurationTally> tallies = configuration_tallies(one);
  REQUIRE(tallies.size() == 1);
  CHECK(tallies[0].all.runs == 3);
  double score = 0.0;
  for (const RunRecord& r : one) score += r.score;
  CHECK(tallies[0].all.mean_score() == Approx(score / 3));
  fs::remove_all(request.out.parent_path());
}

TEST_CASE("experiment: one writer per output directory", "[bench][lock]") {
  const fs::path dir = scratch("lock") / "out";
  std::string error;
  {
    std::optional<DirectoryLock> first = DirectoryLock::acquire(dir, "first writer", error);
    REQUIRE(first);
    CHECK(fs::is_directory(dir));
    CHECK(fs::exists(dir / kLockFileName));
    // flock conflicts between two open files even within one process.
    const std::optional<DirectoryLock> second = DirectoryLock::acquire(dir, "second writer", error);
    CHECK_FALSE(second);
    CHECK(error.find("in use: it is being written by pid " + std::to_string(::getpid())) !=
          std::string::npos);
    CHECK(error.find("(first writer, since ") != std::string::npos);
    const std::optional<std::string> writer = directory_writer(dir);
    REQUIRE(writer);
    CHECK(writer->find("first writer") != std::string::npos);
  }
  // Released without keep(): the lock file is removed, and so is the directory it created.
  CHECK_FALSE(fs::exists(dir));
  CHECK_FALSE(directory_writer(dir));
  {
    std::optional<DirectoryLock> lock = DirectoryLock::acquire(dir, "keeper", error);
    REQUIRE(lock);
    lock->keep();
  }
  CHECK(fs::is_directory(dir));
  CHECK(fs::is_empty(dir));
  // A lock file left behind by a killed writer (no process holds it) is taken over.
  { std::ofstream(dir / kLockFileName) << "pid 1 on nowhere (a killed bench)\n"; }
  CHECK_FALSE(directory_writer(dir));
  CHECK(DirectoryLock::acquire(dir, "after the kill", error));
  fs::remove_all(dir.parent_path());
}
