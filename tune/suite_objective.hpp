// SPDX-License-Identifier: GPL-3.0-or-later
// The suite objective of `fuzzynav tune --suite SUITE.json` (docs/tuning.md): each candidate
// rulebase is benchmarked over the suite's runs exactly as `fuzzynav bench` runs them (the same
// worlds, scenarios, controllers, friction values, engine, integrator and navigator: the
// experiment runner's plan_bench and context; each run through experiment::run_one, its record
// made by experiment::run_record_line, the line runs.jsonl would get), and a metric is the mean
// over the runs of a numeric field of those records.
//
// Metrics: any numeric (or boolean: 0/1) field of a runs.jsonl record: score, success,
// trip_time_s, rms_jerk, energy_j, collisions, min_clearance_m, path_length_m, ... A field that
// is null in a run (a metric with no value there) is left out of that mean; trip_time_s of a run
// that did not reach the goal counts as the run's time limit instead. The clock-dependent fields
// (wall_time_s, real_time_factor, cpu_time_s) are refused: they are not deterministic.
//
// Runs of all the candidates of a batch are spread over the pool's threads; each result is kept
// by (candidate, run) and averaged in run order, so the metrics do not depend on --jobs.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzy_engine/model.hpp"
#include "experiment/runner.hpp"
#include "sim/suite.hpp"
#include "tune/pool.hpp"

namespace fuzzynav::tune {

// What the runs of a suite share, as `bench` sets them up (experiment::load_bench_inputs and
// plan_bench). `context.navigator` is not used (each candidate gets its own evaluator of its
// model); what the context points to (vehicle, navigation) must outlive the objective. The
// candidates keep the rulebase's variables, so the navigator bound to the start's rulebase
// (`context.navigation`) serves them all.
struct SuiteSetup {
  std::string name;  // the suite's name
  std::vector<sim::SuiteWorld> worlds;
  std::vector<experiment::BatchRun> runs;
  experiment::BatchContext context;
  std::string engine = "native";  // the evaluator backend of every run
};

// The metric names a suite objective accepts (those of a runs.jsonl record of `setup`), for
// messages; and whether `name` is one (a region deviation "rms_center_deviation_m.<region>"
// is accepted when some world names that region).
std::vector<std::string> suite_metric_names(const SuiteSetup& setup);
// nullopt if `name` can be an objective, else why not (with a suggestion).
std::optional<std::string> check_suite_metric(const SuiteSetup& setup, std::string_view name);

class SuiteObjective {
 public:
  // `metrics`: the names to average (checked with check_suite_metric; throws TuneError(usage)).
  SuiteObjective(const SuiteSetup& setup, std::vector<std::string> metrics);

  const SuiteSetup& setup() const { return *setup_; }
  const std::vector<std::string>& metrics() const { return metrics_; }
  std::size_t run_count() const { return setup_->runs.size(); }

  // The metric means of each candidate model (one vector per model, in `metrics` order).
  // Throws what a run throws (a model the engine cannot take: fuzzy::CompileError).
  std::vector<std::vector<double>> evaluate(std::span<const fuzzy::EngineModel* const> models,
                                            Pool& pool) const;

 private:
  const SuiteSetup* setup_;
  std::vector<std::string> metrics_;
};

}  // namespace fuzzynav::tune
