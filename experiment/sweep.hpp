// SPDX-License-Identifier: GPL-3.0-or-later
// `fuzzynav sweep` as a library call (docs/benchmarks.md, "Sweeps"): one scenario, the grid
// that --set / --scale options span over JSON pointers into the resolved scenario, the vehicle
// file and the resolved navigator, each point x controller x mu run as `fuzzynav run` runs it,
// on threads, into DIR/runs.jsonl (locked, appended as runs end, resumable), DIR/summary.csv
// and DIR/report.html.
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "experiment/inputs.hpp"
#include "experiment/records.hpp"
#include "experiment/runner.hpp"
#include "experiment/sweep_spec.hpp"

namespace fuzzynav::experiment {

struct SweepRequest {
  std::string scenario;
  std::vector<SweepOption> options;      // in the order given: the grid's axes
  std::vector<std::string> controllers;  // empty: kinematic and dynamic
  std::vector<double> mu;                // empty: each point's own floor (no --mu)
  bool mu_log = false;                   // --mu given as A:B:N:log
  RunInputs inputs;                      // --rulebase, --navigator, --vehicle, --engine, --integrator
  unsigned jobs = 1;
  bool resume = false;
  std::filesystem::path out;
  bool quiet = false;
};

// One point of the grid with everything its runs share.
struct SweepPoint {
  std::vector<std::size_t> value_index;  // per option, into its list
  std::vector<SweepValue> values;        // per option: the value (the factor for --scale)
  std::vector<std::pair<std::string, SweepValue>> parameters;  // every pointer and the value it got
  std::string rulebase_path;                                   // the point's rulebase file
  std::shared_ptr<const vehicle::Params> vehicle;
  BatchContext context;
};

// The navigators of a sweep's points: one per rulebase file (and engine), compiled once.
struct SweepNavigator;

struct SweepPlan {
  std::vector<SweepOption> options;
  std::vector<std::string> controllers;
  std::vector<double> mu;  // empty: each point's own floor
  std::vector<SweepPoint> points;
  std::vector<sim::SuiteWorld> worlds;  // one per point: id "point/<i>", index i
  std::vector<BatchRun> runs;           // point, then controller, then mu (each with its point's context)
  std::vector<std::shared_ptr<const SweepNavigator>> navigators;
  std::string scenario_path;  // absolute
  std::string scenario_text;  // the file as read (its fingerprint)
};

// Plans a sweep: loads the scenario (with --rulebase, --navigator, --vehicle, --engine,
// --integrator applied), sets every pointer of every point and reads the documents back through
// their readers, loads each point's vehicle, navigator and rulebase (a rulebase that comes from
// the navigator follows a point's edited navigator:/rulebase). A pointer the file lacks, a value of the wrong
// type or one the field's range refuses throws UsageError naming the pointer (and the point), before anything
// runs; invalid files are reported to `err` (nullopt).
std::optional<SweepPlan> plan_sweep(const SweepRequest& request, std::ostream& err);

// The record line of a sweep run: point, parameters, controller, mu, the metrics of metrics.json,
// then success, score, the world fields (world "point/<i>") and the fingerprint.
std::string sweep_record_line(const SweepPlan& plan, const BatchRun& run, const sim::Metrics& metrics);

// DIR/sweep.json: what a sweep directory was made from (for --resume and bench-diff).
std::string sweep_manifest_json(const SweepRequest& request, const SweepPlan& plan);
// The request a sweep.json describes (its options parsed again); nullopt and why in `error`.
std::optional<SweepRequest> read_sweep_manifest(const std::filesystem::path& directory, std::string& error);

struct SweepOutcome {
  std::vector<RunRecord> records;  // sorted
  std::size_t points = 0;
  std::size_t new_runs = 0;
  std::size_t resumed_runs = 0;
  double seconds = 0.0;
  unsigned threads = 1;
};

// The whole sweep: plan, lock `out`, check what is there (--resume), run what is missing, then
// runs.jsonl in grid order, summary.csv, report.html. nullopt after printing why to `err`.
std::optional<SweepOutcome> run_sweep(const SweepRequest& request, std::ostream& err);

}  // namespace fuzzynav::experiment
