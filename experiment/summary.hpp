// SPDX-License-Identifier: GPL-3.0-or-later
// What is computed from a set of run records: the rates and scores per controller x mu (and per
// difficulty and generator), the worst worlds, summary.json and summary.md (docs/benchmarks.md).
// Deterministic: the same set of records gives the same numbers and bytes (records are sorted
// first, wall-clock fields are not used).
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "experiment/records.hpp"
#include "sim/generate_world.hpp"

namespace fuzzynav::experiment {

// Counts over a set of runs.
struct Tally {
  int runs = 0, successes = 0, goals = 0, collided = 0, timeouts = 0, stuck = 0, diverged = 0,
      unreachable = 0;
  double score_sum = 0.0;
  std::vector<double> trip_times;  // runs that reached the goal, in the order added

  void add(const RunRecord& record);
  double rate(int count) const { return runs > 0 ? static_cast<double>(count) / runs : 0.0; }
  double success_rate() const { return rate(successes); }
  double mean_score() const { return runs > 0 ? score_sum / runs : 0.0; }
  double mean_trip_time() const;  // NaN without a run that reached the goal
};

// One controller x mu of a set of records.
struct ConfigurationTally {
  std::string controller;
  double mu = 0.0;
  Tally all;
  std::vector<std::pair<std::string, Tally>> by_difficulty;  // in order of first appearance
  std::vector<std::pair<std::string, Tally>> by_generator;
};
// Sorted: kinematic before dynamic, then mu from high to low.
std::vector<ConfigurationTally> configuration_tallies(std::span<const RunRecord> records);

struct SummaryInfo {
  std::string suite;  // the suite's name
  double nominal_speed = sim::kNominalSpeed;
};

// The worlds with the lowest mean score over their runs (ties: fewer goals reached, then the
// larger mean final distance to the target, then suite order), at most `count`.
struct WorldRanking {
  std::string world;
  std::size_t world_index = 0;
  double mean_score = 0.0;
  int runs = 0;
  int successes = 0;
};
std::vector<WorldRanking> worst_worlds(std::span<const RunRecord> sorted_records, std::size_t count);

// summary.json: per controller x mu: success, collision, timeout, stuck, diverged and unreachable rates,
// mean score, trip-time statistics (runs that reached the goal), and the same per difficulty
// and per generator; then the worst worlds. Deterministic for a set of records (wall-clock
// fields are not in it).
std::string summary_json(std::span<const RunRecord> sorted_records, const SummaryInfo& info);
// summary.md: the same as Markdown tables.
std::string summary_markdown(std::span<const RunRecord> sorted_records, const SummaryInfo& info);

}  // namespace fuzzynav::experiment
