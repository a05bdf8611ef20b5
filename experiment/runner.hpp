// SPDX-License-Identifier: GPL-3.0-or-later
// The experiment runner: the runs of bench, bench-merge, sweep and tune (docs/benchmarks.md,
// docs/architecture.md). A run is a world (a scenario with its optimal path) x controller x
// floor friction, made with a shared context (vehicle, the navigator's prototype evaluator,
// engine, nominal speed); runs are planned, fingerprinted, run on several threads and turned into
// runs.jsonl records here.
//
// Determinism: a run reads only const shared objects (the world's scenario, the vehicle, the
// navigator's prototype) and owns everything it changes (sim/run.hpp), so its metrics depend
// only on its inputs, never on the thread that ran it, the number of threads or the shard. The
// summaries sort the records first, so they are the same bytes for the same set of runs.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "experiment/records.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "sim/run.hpp"
#include "sim/suite.hpp"
#include "vehicle/params.hpp"

namespace fuzzynav::experiment {

// What every run of an experiment shares (const; must outlive the runs).
struct BatchContext {
  const vehicle::Params* vehicle = nullptr;
  const fuzzy::Evaluator* navigator = nullptr;  // the rulebase's evaluator, a prototype: each run clones it
  const nav::Navigator* navigation = nullptr;   // the compiled navigator (features, outputs, layers)
  sim::EngineKind engine = sim::EngineKind::Native;
  double nominal_speed = sim::kNominalSpeed;
  // The inputs a run's metrics depend on besides the world (the rulebase file's text, the
  // vehicle parameters, ...): hashed into every run's fingerprint.
  std::string fingerprint_inputs;
};

struct BatchRun {
  std::size_t world = 0;  // index into the worlds
  sim::ControllerKind controller = sim::ControllerKind::Dynamic;
  double mu = 0.75;
  std::string key;  // run_key(...)
  // The run's own context (a sweep point with its own vehicle); nullptr: the batch's.
  const BatchContext* context = nullptr;
};

// Every world x controller x mu, world by world (controllers, then mu, in the given order).
std::vector<BatchRun> plan_runs(std::span<const sim::SuiteWorld> worlds,
                                std::span<const sim::ControllerKind> controllers, std::span<const double> mu);

// The scenario a run simulates: the world's, with the controller, engine and floor friction
// (sim::apply_mu_override) of the run.
sim::Scenario run_scenario(const sim::SuiteWorld& world, const BatchRun& run, const BatchContext& context);

// A hash of everything the run's metrics depend on (its scenario, the context's inputs, the
// nominal speed and optimal path of its score), as 16 hex digits: a record with the same key and
// fingerprint is the same run.
std::string run_fingerprint(const sim::SuiteWorld& world, const BatchRun& run, const BatchContext& context);

// One run, start to end (with its trace when `trace`): what `fuzzynav run` does with the same
// scenario, vehicle and rulebase.
sim::RunResult run_one(const sim::SuiteWorld& world, const BatchRun& run, const BatchContext& context,
                       bool trace = false);

// Calls `work(i)` for i in [0, count) on `threads` threads (at least one) and hands each result
// to `done(i, result)` on the calling thread only (one writer), in the order they finish. A
// `work` that throws stops the batch: the items under way finish, no new one starts, and the
// exception is rethrown here (as is one thrown by `done`). Setting `*stop` also stops it (no
// exception).
void run_parallel(std::size_t count, unsigned threads, const std::function<sim::RunResult(std::size_t)>& work,
                  const std::function<void(std::size_t, const sim::RunResult&)>& done,
                  const std::atomic<bool>* stop = nullptr);

// Runs `runs` (each with its own context or `context`) through run_parallel.
void run_batch(std::span<const sim::SuiteWorld> worlds, std::span<const BatchRun> runs,
               const BatchContext& context, unsigned threads,
               const std::function<void(std::size_t, const sim::RunResult&)>& done,
               const std::atomic<bool>* stop = nullptr);

// Makes `runs` again with their traces (for reports), on `threads` threads; the results in the
// order of `runs`.
std::vector<sim::RunResult> trace_runs(std::span<const sim::SuiteWorld> worlds,
                                       std::span<const BatchRun> runs, const BatchContext& context,
                                       unsigned threads);

// The JSON line of a finished run (no newline): world, world_index, group, generator,
// difficulty, seed, controller, mu, success, score, optimal_path_length_m, nominal_speed_mps,
// t_opt_s, every metric of metrics.json (sim::metric_fields, flattened), fingerprint.
std::string run_record_line(const sim::SuiteWorld& world, const BatchRun& run, const sim::Metrics& metrics,
                            const BatchContext& context);

// The record of a finished run, as bench writes it and reads it back.
RunRecord make_record(const sim::SuiteWorld& world, const BatchRun& run, const sim::Metrics& metrics,
                      const BatchContext& context);

// The in-memory runner (tune, tests): every run, the records sorted as runs.jsonl is, nothing
// written. `finished(record)` is called on the calling thread as each run ends (progress).
std::vector<RunRecord> run_records(std::span<const sim::SuiteWorld> worlds, std::span<const BatchRun> runs,
                                   const BatchContext& context, unsigned threads,
                                   const std::function<void(const RunRecord&)>& finished = {},
                                   const std::atomic<bool>* stop = nullptr);

}  // namespace fuzzynav::experiment
