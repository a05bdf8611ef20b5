// SPDX-License-Identifier: GPL-3.0-or-later
// `fuzzynav tune` as a library call (docs/tuning.md): fit a rulebase's parameters to data
// (--data) or to closed-loop benchmark objectives over a suite (--suite), one objective (a
// single-objective optimiser, default CMA-ES) or several (NSGA-II, a Pareto front), with the
// constraints and mirror ties of tune/parameters.hpp, held-out validation with early stopping,
// resumable history, and the outputs in DIR: tuned.EXT, tune.json, history.jsonl,
// validation.jsonl, pareto.jsonl with one rulebase file per member, report.html.
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "dsl/rulebase.hpp"
#include "fuzzy_engine/coverage.hpp"
#include "fuzzy_engine/model.hpp"
#include "tune/data.hpp"
#include "tune/history.hpp"
#include "tune/optimiser.hpp"
#include "tune/parameters.hpp"
#include "tune/suite_objective.hpp"

namespace fuzzynav::tune {

inline constexpr std::size_t kDefaultDataBudget = 2000;
inline constexpr std::size_t kDefaultSuiteBudget = 300;
// --keep's default with --suite (each one that is not an objective).
inline constexpr const char* kDefaultKeep[] = {"success", "collisions"};

struct ObjectiveSpec {
  std::string metric;  // data: "rmse" or "rmse.<output>"; suite: a runs.jsonl metric
  bool maximize = false;
};

struct TuneRequest {
  fuzzy::EngineModel model;  // the rulebase, loaded
  std::string rulebase;      // its file, as given
  dsl::Format format = dsl::Format::Fll;
  SpaceOptions space;
  // Exactly one of data / suite (each must outlive the call); validation of the same kind.
  const DataSet* data = nullptr;
  const DataSet* validation_data = nullptr;
  const SuiteSetup* suite = nullptr;
  const SuiteSetup* validation_suite = nullptr;
  std::string data_file, suite_file, validation_file;  // as given (recorded)
  std::vector<ObjectiveSpec> objectives;               // empty: minimize rmse (data) / maximize score (suite)
  // --keep: metrics no candidate may do worse on than the start (suite only); nullopt: the
  // default, kDefaultKeep (those that are not objectives); empty: none.
  std::optional<std::vector<std::string>> keep;
  OptimiserSettings optimiser;  // budget 0: kDefaultDataBudget / kDefaultSuiteBudget
  unsigned jobs = 1;
  std::size_t patience = 5;  // validation checks without improvement before the search stops
  // The exact coverage check of the start and the tuned rulebase (fuzzy::exact_coverage): its
  // box budget, as `validate --coverage --box-budget`.
  std::size_t coverage_box_budget = 300'000;
  bool resume = false;
  bool quiet = false;  // no progress on stderr
  std::filesystem::path out;
  std::string command;  // the command line, recorded in the outputs
};

// One evaluated candidate.
struct Evaluated {
  std::vector<double> values;      // every parameter (ParameterSpace order)
  std::vector<double> objectives;  // natural units (NaN: undefined), in the objectives' order
  NamedValues metrics;             // what else was measured with it
  bool feasible = true;            // no --keep metric worse than the start's
};

// A metric the candidates must not do worse on than the start (--keep).
struct KeptMetric {
  std::string metric;
  bool higher_is_better = true;
  double floor = 0.0;  // the start's value
};

// Whether a larger value of a suite metric is better (success, score, reached_goal,
// min_clearance_m, mean_speed_mps, max_speed_mps); every other metric is better smaller.
bool higher_is_better(std::string_view metric);

struct ValidationCheck {
  std::size_t evaluation = 0;      // the training evaluation checked
  std::vector<double> objectives;  // on the validation set
};

struct ParetoMember {
  std::size_t evaluation = 0;
  std::string file;  // in DIR
};

struct CoverageSummary {
  double threshold = 0.1;
  bool proven = false;
  double uncovered_fraction = 0.0;
  double undecided_fraction = 0.0;
  double lowest_bound = 0.0;
  std::size_t uncovered_boxes = 0;
};

struct TuneResult {
  std::string kind;  // "data" or "suite"
  std::vector<ObjectiveSpec> objectives;
  std::vector<KeptMetric> keep;
  OptimiserRun optimiser;
  std::uint64_t seed = 1;
  std::size_t budget = 0;
  std::string inputs;  // the inputs' hash (history lines carry it)
  std::vector<Evaluated> history;
  std::size_t resumed = 0;                     // evaluations taken from an earlier run's history.jsonl
  std::size_t start = 0;                       // index of the start's evaluation (0)
  std::size_t tuned = 0;                       // index of the chosen candidate
  std::vector<ValidationCheck> validation;     // in order; [0] is the start's
  std::optional<std::size_t> best_validation;  // index into `validation`
  bool stopped_early = false;
  std::vector<ParetoMember> pareto;  // two or more objectives: the non-dominated candidates
  std::optional<std::vector<double>> tuned_validation;  // the chosen candidate's validation objectives
  std::vector<std::vector<double>> pareto_validation;   // per member, with --validate
  CoverageSummary coverage_initial, coverage_tuned;
  std::vector<fuzzy::Box> new_gaps;  // proven gaps of the tuned rulebase where the start was covered
  std::string tuned_file;            // tuned.EXT in DIR
  double seconds = 0.0;
  double evaluations_per_second = 0.0;  // of the evaluations made in this run
  double runs_per_second = 0.0;         // suite: simulation runs per second
  std::size_t runs_per_evaluation = 0;
  unsigned threads = 1;
};

// Runs the search and writes DIR. Throws TuneError (usage or input errors not found earlier),
// common::OutputError when an output cannot be written. nullopt after printing to `err` why the
// run cannot start (DIR holds another run, a history that does not fit).
std::optional<TuneResult> run_tune(const TuneRequest& request, std::ostream& err);

// The objective names a data set offers ("rmse", "rmse.<output>" for each target column).
std::vector<std::string> data_metric_names(const DataSet& data, const fuzzy::EngineModel& model);

}  // namespace fuzzynav::tune
