// SPDX-License-Identifier: GPL-3.0-or-later
// `fuzzynav bench-diff DIR_A DIR_B --out DIR` as a library call (docs/benchmarks.md, "Comparing
// two experiments"): two bench (or two sweep) outputs of the same suite (or sweep) compared run
// by run. Per controller x mu the rates and scores of A and B and their deltas; the runs gained
// (a success in B, not in A) and lost (a success in A, not in B) with their end reasons;
// DIR/diff.json and DIR/report.html with both runs' traces on one map for every world that
// changed.
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "experiment/records.hpp"
#include "experiment/summary.hpp"

namespace fuzzynav::experiment {

struct DiffRequest {
  std::filesystem::path a, b;
  std::filesystem::path out;
  unsigned jobs = 1;  // threads for re-making the changed runs' traces
};

// A run present in both directories.
struct RunChange {
  std::string world;
  std::size_t world_index = 0;
  std::string controller;
  double mu = 0.0;
  bool success_a = false, success_b = false;
  std::string end_reason_a, end_reason_b;
  long collisions_a = 0, collisions_b = 0;
  std::optional<double> trip_a, trip_b;
  double distance_a = 0.0, distance_b = 0.0;  // final distance to the target
};

// One controller x mu over the runs both directories have.
struct ConfigurationDelta {
  std::string controller;
  double mu = 0.0;
  Tally a, b;
  // Trip times of the runs that reached the goal in both (paired, so that a run gained or lost
  // does not move the mean): their means in A and B.
  std::size_t paired_trips = 0;
  double mean_trip_a = 0.0, mean_trip_b = 0.0;
};

struct DiffOutcome {
  std::string kind;  // "bench" or "sweep"
  std::string name;  // the suite's name, or the sweep's scenario
  std::size_t compared = 0, only_a = 0, only_b = 0;
  std::vector<ConfigurationDelta> configurations;
  std::vector<RunChange> gained;   // success in B, not in A
  std::vector<RunChange> lost;     // success in A, not in B
  std::vector<RunChange> changed;  // every run whose success or end reason differs (gained and lost too)
  std::size_t worlds_changed = 0;
  std::size_t maps = 0;     // worlds drawn with both traces in report.html
  std::string traces_note;  // why some or all maps are missing, if they are
};

// Compares the directories and writes DIR/diff.json and DIR/report.html. nullopt after saying
// why on `err` when they are not comparable (not experiment outputs, of different kinds, of
// different suites or sweeps, still being written, no run in common) or `out` cannot be
// locked. Throws UsageError when `out` is one of the two, or A and B are the same directory.
std::optional<DiffOutcome> diff_experiments(const DiffRequest& request, std::ostream& err);

// diff.json's text for an outcome.
std::string diff_json(const DiffRequest& request, const DiffOutcome& outcome);

}  // namespace fuzzynav::experiment
