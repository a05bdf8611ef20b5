// SPDX-License-Identifier: GPL-3.0-or-later
// `fuzzynav bench` and `fuzzynav bench-merge` as library calls (docs/benchmarks.md): plan a
// suite's runs (worlds x controllers x mu, a shard of them), run them on threads into an output
// directory (locked, appended to as runs finish, resumable), merge shards; the commands only
// parse options and print. tune and tests use plan_bench + run_records to run a suite in memory.
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "experiment/inputs.hpp"
#include "experiment/records.hpp"
#include "experiment/runner.hpp"

namespace fuzzynav::experiment {

// A suite's runs, planned once: the worlds they need (generated or loaded) and the runs.
struct BenchPlan {
  std::vector<std::string> controllers;
  std::vector<double> mu;
  unsigned shard = 1, shard_count = 1;
  std::vector<sim::SuiteWorld> worlds;  // the worlds of the planned runs, in suite order
  std::vector<BatchRun> runs;           // in suite order: world, controller, mu
  double expand_seconds = 0.0;          // time spent making the worlds
};

// Plans the runs of `inputs`' suite: `controllers` and `mu` (empty: the suite's), the shard's
// share of them, the worlds made on `threads` threads (with inputs.integrator applied). nullopt
// after printing why to `err` (a world that cannot be generated, a scenario file's errors).
std::optional<BenchPlan> plan_bench(const BenchInputs& inputs, std::vector<std::string> controllers,
                                    std::vector<double> mu, unsigned shard, unsigned shard_count,
                                    unsigned threads, std::ostream& err);

// The shards of a bench: --shard K/N with 1 <= K <= N <= kMaxShards.
inline constexpr unsigned kMaxShards = 100000;
// "K/N" read; nullopt when it is not of that form or out of range.
std::optional<std::pair<unsigned, unsigned>> parse_shard(std::string_view text);

// Why a record is not among the runs of these controllers, friction values and shard (nullopt:
// it is, as far as they tell).
std::optional<std::string> plan_excludes(const RunRecord& record, const std::vector<std::string>& controllers,
                                         const std::vector<double>& mu, unsigned shard, unsigned shard_count);

// Whether a record is one of the planned runs, made from the same inputs: nullopt, or what is
// wrong with it (a run that is not in the plan, other inputs, fields that do not belong to the
// planned world, a success or score that its metrics contradict). `planned` is the plan's run
// of the record's key, or nullptr.
std::optional<std::string> check_record(const RunRecord& record, const BatchRun* planned,
                                        const BenchPlan& plan, const BatchContext& context);

struct BenchRequest {
  std::string suite;
  RunInputs inputs;
  std::vector<std::string> controllers;  // empty: the suite's
  std::vector<double> mu;                // empty: the suite's
  unsigned jobs = 1;
  unsigned shard = 1, shard_count = 1;
  bool resume = false;
  std::filesystem::path out;
  std::size_t worst = 6;  // worst worlds with traces in report.html
  bool quiet = false;     // no progress on stderr
};

struct BenchOutcome {
  std::string suite_name;
  std::vector<RunRecord> records;  // every run of the directory, sorted
  std::size_t new_runs = 0;
  std::size_t resumed_runs = 0;
  double seconds = 0.0;
  unsigned threads = 1;
};

// The whole bench: loads the inputs, locks `out`, checks what is there (--resume), runs the
// missing runs appending each record as it ends, then rewrites runs.jsonl in suite order and
// writes summary.json, summary.md and report.html. nullopt after printing why to `err` (invalid
// input, a directory in use or made from other inputs: exit status 1). Throws sim::OutputError
// when an output cannot be written.
std::optional<BenchOutcome> run_bench(const BenchRequest& request, std::ostream& err);

struct MergeRequest {
  std::vector<std::string> directories;
  std::filesystem::path out;
  std::size_t worst = 6;
  unsigned jobs = 1;
};

struct MergeOutcome {
  std::vector<RunRecord> records;  // sorted
  std::size_t directories = 0;
  bool checked = false;  // the suite was there as it was: each record checked against its plan
};

// Joins bench output directories (shards, or separate runs of one suite) into `out`. Refuses
// directories of other suites or inputs, a run found twice, a directory still being written,
// and records that are not runs of the benches' plan. Throws UsageError when `out` is one of
// the directories.
std::optional<MergeOutcome> merge_benches(const MergeRequest& request, std::ostream& err);

}  // namespace fuzzynav::experiment
