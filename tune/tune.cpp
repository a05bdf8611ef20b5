// SPDX-License-Identifier: GPL-3.0-or-later
#include "tune/tune.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <ostream>

#include "fuzzy_engine/engine.hpp"
#include "common/output.hpp"
#include "experiment/directory.hpp"
#include "experiment/records.hpp"
#include "tune/detail/outputs.hpp"
#include "tune/pool.hpp"

namespace fuzzynav::tune {

namespace {

constexpr double kUndefinedCost = 1e300;  // an undefined objective counts as the worst
constexpr std::size_t npos = static_cast<std::size_t>(-1);

// ---------------------------------------------------------------------------------------------
// What an evaluation measures: the objectives first, then other metrics.

class Measure {
 public:
  virtual ~Measure() = default;
  const std::vector<std::string>& names() const { return names_; }
  // One row of values (names() order) per model.
  virtual std::vector<std::vector<double>> measure(const std::vector<fuzzy::EngineModel>& models,
                                                   Pool& pool) const = 0;
  virtual std::size_t runs() const { return 0; }

 protected:
  std::vector<std::string> names_;
};

class DataMeasure final : public Measure {
 public:
  DataMeasure(const DataSet& data, const fuzzy::EngineModel& model,
              const std::vector<ObjectiveSpec>& objectives)
      : objective_(data, model) {
    for (const ObjectiveSpec& o : objectives) names_.push_back(o.metric);
    for (const std::string& n : data_metric_names(data, model))
      if (std::find(names_.begin(), names_.end(), n) == names_.end()) names_.push_back(n);
  }
  std::vector<std::vector<double>> measure(const std::vector<fuzzy::EngineModel>& models,
                                           Pool& pool) const override {
    std::vector<fuzzy::Engine> engines;
    engines.reserve(models.size());
    for (const fuzzy::EngineModel& m : models) engines.push_back(fuzzy::compile(m));
    std::vector<const fuzzy::Engine*> pointers;
    for (const fuzzy::Engine& e : engines) pointers.push_back(&e);
    const std::vector<DataCost> costs = objective_.evaluate(pointers, pool);
    std::vector<std::vector<double>> rows;
    for (const DataCost& c : costs) {
      std::vector<double> row;
      for (const std::string& n : names_) {
        if (n == "rmse") {
          row.push_back(c.rmse);
          continue;
        }
        const auto& outputs = objective_.output_names();
        const auto at = std::find(outputs.begin(), outputs.end(), n);
        row.push_back(at == outputs.end() ? std::nan("")
                                          : c.output_rmse[static_cast<std::size_t>(at - outputs.begin())]);
      }
      rows.push_back(std::move(row));
    }
    return rows;
  }

 private:
  DataObjective objective_;
};

class SuiteMeasure final : public Measure {
 public:
  SuiteMeasure(const SuiteSetup& setup, const std::vector<ObjectiveSpec>& objectives,
               const std::vector<KeptMetric>& keep)
      : objective_(setup, names_for(setup, objectives, keep)) {
    names_ = objective_.metrics();
  }
  std::vector<std::vector<double>> measure(const std::vector<fuzzy::EngineModel>& models,
                                           Pool& pool) const override {
    std::vector<const fuzzy::EngineModel*> pointers;
    for (const fuzzy::EngineModel& m : models) pointers.push_back(&m);
    return objective_.evaluate(pointers, pool);
  }
  std::size_t runs() const override { return objective_.run_count(); }

 private:
  static std::vector<std::string> names_for(const SuiteSetup& setup,
                                            const std::vector<ObjectiveSpec>& objectives,
                                            const std::vector<KeptMetric>& keep) {
    std::vector<std::string> names;
    for (const ObjectiveSpec& o : objectives) names.push_back(o.metric);
    for (const KeptMetric& k : keep) names.push_back(k.metric);
    // The headline metrics go with every evaluation (the report shows them).
    for (const char* extra : {"score", "success", "trip_time_s", "collisions"})
      if (std::find(names.begin(), names.end(), extra) == names.end() && !check_suite_metric(setup, extra))
        names.push_back(extra);
    return names;
  }
  SuiteObjective objective_;
};

// ---------------------------------------------------------------------------------------------

struct ResumeMismatch {
  std::string message;
};

std::string hex(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::uint64_t hash_data(const DataSet& d, std::uint64_t h) {
  h = experiment::fnv1a64(
      std::string_view(reinterpret_cast<const char*>(d.inputs.data()), d.inputs.size() * sizeof(double)), h);
  h = experiment::fnv1a64(
      std::string_view(reinterpret_cast<const char*>(d.targets.data()), d.targets.size() * sizeof(double)),
      h);
  for (std::size_t o : d.target_output) h = experiment::fnv1a64(std::to_string(o) + ",", h);
  return h;
}

std::uint64_t hash_suite(const SuiteSetup& s, std::uint64_t h) {
  h = experiment::fnv1a64(s.name + "|" + s.engine + "|" + s.context.fingerprint_inputs, h);
  for (const experiment::BatchRun& run : s.runs)
    h = experiment::fnv1a64(
        run.key + "=" + experiment::run_fingerprint(s.worlds[run.world], run, s.context) + "\n", h);
  return h;
}

// The hash of everything the sequence of evaluations depends on.
std::string inputs_fingerprint(const TuneRequest& r, const ParameterSpace& space,
                               const OptimiserSettings& settings,
                               const std::vector<ObjectiveSpec>& objectives) {
  std::uint64_t h = experiment::fnv1a64("fuzzynav tune 1\n");
  const dsl::WriteResult json = dsl::write_rulebase(r.model, dsl::Format::Json);
  h = experiment::fnv1a64(json.text ? *json.text : r.rulebase, h);
  for (std::size_t i = 0; i < space.parameters().size(); ++i) {
    const Parameter& p = space.parameters()[i];
    h = experiment::fnv1a64(p.name + (space.is_free(i) ? " free " : " fixed ") + number_text(p.lower) + " " +
                                number_text(p.upper) + "\n",
                            h);
  }
  h = experiment::fnv1a64(space.mirror_description() + "\n", h);
  for (const ObjectiveSpec& o : objectives)
    h = experiment::fnv1a64(o.metric + (o.maximize ? " max\n" : " min\n"), h);
  h = experiment::fnv1a64(settings.method + " " + std::to_string(settings.population) + " " +
                              std::to_string(settings.seed) + " " + std::to_string(settings.budget) + " " +
                              std::to_string(r.patience) + "\n",
                          h);
  if (r.data) h = hash_data(*r.data, h);
  if (r.validation_data) h = hash_data(*r.validation_data, experiment::fnv1a64("validation\n", h));
  if (r.suite) h = hash_suite(*r.suite, h);
  if (r.validation_suite) h = hash_suite(*r.validation_suite, experiment::fnv1a64("validation\n", h));
  return hex(h);
}

// ---------------------------------------------------------------------------------------------
// Progress on stderr: a bar redrawn in place on a terminal, a line per tenth otherwise.

class Progress {
 public:
  Progress(std::size_t total, bool quiet)
      : total_(total),
        quiet_(quiet || total == 0),
        tty_(::isatty(STDERR_FILENO) == 1),
        start_(Clock::now()) {}

  void update(std::size_t done, std::size_t made, const std::string& best) {
    if (quiet_) return;
    const double elapsed = seconds();
    const std::size_t shown = std::min(done, total_);
    // ETA from the evaluations made in this run (a resumed prefix costs nothing).
    const double per = made > 0 ? elapsed / static_cast<double>(made) : 0.0;
    const double eta = per * static_cast<double>(total_ - shown);
    const double rate = elapsed > 0 ? static_cast<double>(made) / elapsed : 0.0;
    if (tty_) {
      if (shown < total_ && elapsed - last_draw_ < 0.1) return;
      last_draw_ = elapsed;
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(kWidth * shown / total_);
      std::fprintf(stderr, "\r[%s%s] %zu/%zu evaluations  best %s  %.1f/s  ETA %s ",
                   std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), shown, total_,
                   best.c_str(), rate, clock_text(eta).c_str());
      std::fflush(stderr);
      drawn_ = true;
    } else {
      const std::size_t tenth = 10 * shown / total_;
      if (tenth == last_tenth_ && shown < total_) return;
      last_tenth_ = tenth;
      std::fprintf(stderr, "tune: %zu/%zu evaluations (%.0f%%), best %s, %.1f evaluations/s, ETA %s\n", shown,
                   total_, 100.0 * static_cast<double>(shown) / static_cast<double>(total_), best.c_str(),
                   rate, clock_text(eta).c_str());
    }
  }
  void finish() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  static std::string clock_text(double seconds) {
    const long total = std::lround(seconds);
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld", total / 60, total % 60);
    return buffer;
  }
  std::size_t total_;
  bool quiet_, tty_;
  Clock::time_point start_;
  double last_draw_ = -1.0;
  std::size_t last_tenth_ = static_cast<std::size_t>(-1);
  bool drawn_ = false;
};

// ---------------------------------------------------------------------------------------------
// Evaluations: decoded, measured (or taken from the resumed history), recorded.

class Recorder {
 public:
  Recorder(const ParameterSpace& space, const Measure& measure, std::size_t objectives, Pool& pool,
           std::vector<HistoryEntry> memo, const std::filesystem::path& file,
           std::optional<std::uintmax_t> keep, std::string inputs)
      : space_(space),
        measure_(measure),
        objectives_(objectives),
        pool_(pool),
        memo_(std::move(memo)),
        appender_(file, keep),
        inputs_(std::move(inputs)) {
    for (std::size_t i = 0; i < space.parameters().size(); ++i)
      if (space.is_free(i)) free_.push_back(i);
  }

  // Measures the values (rows in names() order); `validates`: for validation lines.
  std::vector<std::vector<double>> measure(const std::vector<std::vector<double>>& values,
                                           const std::vector<std::size_t>& validates = {}) {
    const std::size_t first = count_;
    std::vector<std::vector<double>> rows(values.size());
    std::vector<std::size_t> missing;
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::size_t index = first + i;
      if (index < memo_.size()) {
        rows[i] = from_memo(memo_[index], values[i], index);
        ++resumed_;
      } else {
        missing.push_back(i);
      }
    }
    if (!missing.empty()) {
      std::vector<fuzzy::EngineModel> models;
      for (std::size_t i : missing) models.push_back(space_.model_for(values[i]));
      const std::vector<std::vector<double>> measured = measure_.measure(models, pool_);
      for (std::size_t k = 0; k < missing.size(); ++k) rows[missing[k]] = measured[k];
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::size_t index = first + i;
      if (index < memo_.size()) continue;
      HistoryEntry e;
      e.evaluation = index;
      e.inputs = inputs_;
      if (!validates.empty()) e.validates = validates[i];
      for (std::size_t p : free_) e.parameters.emplace_back(space_.parameters()[p].name, values[i][p]);
      for (std::size_t m = 0; m < measure_.names().size(); ++m)
        (m < objectives_ ? e.objectives : e.metrics).emplace_back(measure_.names()[m], rows[i][m]);
      appender_.append(history_line(e));
      ++made_;
    }
    count_ += values.size();
    return rows;
  }

  std::size_t count() const { return count_; }
  std::size_t made() const { return made_; }
  std::size_t resumed() const { return resumed_; }
  void sync() { appender_.sync(); }

 private:
  std::vector<double> from_memo(const HistoryEntry& e, const std::vector<double>& values,
                                std::size_t index) const {
    bool same = e.parameters.size() == free_.size();
    for (std::size_t k = 0; same && k < free_.size(); ++k)
      same = e.parameters[k].first == space_.parameters()[free_[k]].name &&
             e.parameters[k].second == values[free_[k]];
    const auto& names = measure_.names();
    same = same && e.objectives.size() + e.metrics.size() == names.size();
    std::vector<double> row;
    for (std::size_t m = 0; same && m < names.size(); ++m) {
      const auto& [name, value] = m < objectives_ ? e.objectives[m] : e.metrics[m - objectives_];
      same = name == names[m];
      row.push_back(value);
    }
    if (!same)
      throw ResumeMismatch{"evaluation " + std::to_string(index) +
                           " of the history is not the one this search makes next (the inputs or the program "
                           "changed); choose another --out"};
    return row;
  }

  const ParameterSpace& space_;
  const Measure& measure_;
  std::size_t objectives_;
  Pool& pool_;
  std::vector<HistoryEntry> memo_;
  experiment::RunsAppender appender_;
  std::string inputs_;
  std::vector<std::size_t> free_;
  std::size_t count_ = 0, made_ = 0, resumed_ = 0;
};

// The costs the optimiser minimises: the objectives (maximised ones negated, an undefined one
// the worst), and for a candidate worse than the start on a --keep metric, every cost moved
// behind every feasible candidate's (Deb's feasibility rule: infeasible ones are ordered by how
// far they fall short, then by their objectives).
constexpr double kInfeasibleOffset = 1e9;

struct CostModel {
  std::vector<ObjectiveSpec> objectives;
  std::vector<KeptMetric> keep;
  std::vector<std::size_t> keep_column;  // in the measure's rows

  std::vector<double> costs(const std::vector<double>& row, bool* feasible = nullptr) const {
    std::vector<double> c;
    for (std::size_t k = 0; k < objectives.size(); ++k) {
      const double v = row[k];
      c.push_back(std::isfinite(v) ? (objectives[k].maximize ? -v : v) : kUndefinedCost);
    }
    double shortfall = 0.0;
    for (std::size_t k = 0; k < keep.size(); ++k) {
      const double v = row[keep_column[k]];
      if (!std::isfinite(v)) {
        shortfall += 1.0;
        continue;
      }
      shortfall += std::max(0.0, keep[k].higher_is_better ? keep[k].floor - v : v - keep[k].floor);
    }
    if (feasible) *feasible = shortfall == 0.0;
    if (shortfall > 0.0)
      for (double& x : c) x = std::min(kUndefinedCost, kInfeasibleOffset * (1.0 + shortfall) + x);
    return c;
  }
};

bool dominates(const std::vector<double>& a, const std::vector<double>& b) {
  bool better = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k] > b[k]) return false;
    better = better || a[k] < b[k];
  }
  return better;
}

std::string short_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

// The exact coverage of a model (its proven gaps), or nullopt when it cannot be analysed.
std::optional<fuzzy::ExactCoverage> coverage_of(const fuzzy::EngineModel& model, std::size_t box_budget) {
  fuzzy::ExactCoverageOptions options;
  options.box_budget = box_budget;
  try {
    return fuzzy::exact_coverage(model, options);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

CoverageSummary summary_of(const fuzzy::ExactCoverage& c) {
  CoverageSummary s;
  s.proven = c.proven;
  s.uncovered_fraction = c.uncovered_fraction;
  s.undecided_fraction = c.undecided_fraction;
  s.lowest_bound = c.lowest_bound;
  s.uncovered_boxes = c.uncovered.size();
  return s;
}

void check_request(const TuneRequest& r) {
  if ((r.data != nullptr) == (r.suite != nullptr))
    throw TuneError(true, "give one of --data DATA.csv and --suite SUITE.json");
  if (r.validation_data && !r.data) throw TuneError(true, "--validate with a CSV file needs --data");
  if (r.validation_suite && !r.suite) throw TuneError(true, "--validate with a suite needs --suite");
  if (r.jobs == 0) throw TuneError(true, "--jobs must be at least 1");
}

}  // namespace

bool higher_is_better(std::string_view metric) {
  return metric == "success" || metric == "score" || metric == "reached_goal" ||
         metric == "min_clearance_m" || metric == "mean_speed_mps" || metric == "max_speed_mps";
}

std::vector<std::string> data_metric_names(const DataSet& data, const fuzzy::EngineModel& model) {
  std::vector<std::string> names{"rmse"};
  for (std::size_t o : data.target_output) names.push_back("rmse." + model.outputs[o].name);
  return names;
}

std::optional<TuneResult> run_tune(const TuneRequest& request, std::ostream& err) {
  const auto started = std::chrono::steady_clock::now();
  check_request(request);
  TuneResult result;
  result.kind = request.data ? "data" : "suite";
  result.objectives = request.objectives;
  if (result.objectives.empty())
    result.objectives.push_back(request.data ? ObjectiveSpec{"rmse", false} : ObjectiveSpec{"score", true});
  for (std::size_t i = 0; i < result.objectives.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (result.objectives[i].metric == result.objectives[j].metric)
        throw TuneError(true, "the objective '" + result.objectives[i].metric + "' is given twice");
  if (request.data) {
    const std::vector<std::string> names = data_metric_names(*request.data, request.model);
    for (const ObjectiveSpec& o : result.objectives) {
      if (std::find(names.begin(), names.end(), o.metric) != names.end()) continue;
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      throw TuneError(true, "'" + o.metric + "' is not an objective of --data (it has: " + list + ")");
    }
    for (const ObjectiveSpec& o : result.objectives)
      if (o.maximize)
        throw TuneError(true, "--maximize " + o.metric + ": an error is minimised (--minimize)");
  }

  // --keep: by default a suite tuning keeps the start's success rate and does not collide more
  // often (a faster rulebase that ends its failed runs in a wall instead of stuck is no better).
  std::vector<std::string> keep_names;
  if (request.keep)
    keep_names = *request.keep;
  else if (request.suite)
    for (const char* name : kDefaultKeep)
      if (std::none_of(result.objectives.begin(), result.objectives.end(),
                       [&](const ObjectiveSpec& o) { return o.metric == name; }))
        keep_names.emplace_back(name);
  if (request.data && !keep_names.empty())
    throw TuneError(true, "--keep is for suite metrics; it needs --suite");
  for (const std::string& name : keep_names) {
    if (const auto why = check_suite_metric(*request.suite, name)) throw TuneError(true, "--keep " + *why);
    for (const ObjectiveSpec& o : result.objectives)
      if (o.metric == name) throw TuneError(true, "--keep " + name + ": it is an objective already");
    for (const KeptMetric& k : result.keep)
      if (k.metric == name) throw TuneError(true, "--keep " + name + " is given twice");
    result.keep.push_back({name, higher_is_better(name), 0.0});
  }

  const ParameterSpace space(request.model, request.space);
  for (const std::string& w : space.warnings()) err << request.rulebase << ": warning: " << w << "\n";
  OptimiserSettings settings = request.optimiser;
  if (settings.budget == 0) settings.budget = request.data ? kDefaultDataBudget : kDefaultSuiteBudget;
  settings.objectives = result.objectives.size();
  settings = resolve_settings(settings, space.dimension());
  result.seed = settings.seed;
  result.budget = settings.budget;

  std::unique_ptr<Measure> measure, validation_measure;
  if (request.data) {
    measure = std::make_unique<DataMeasure>(*request.data, request.model, result.objectives);
    if (request.validation_data)
      validation_measure =
          std::make_unique<DataMeasure>(*request.validation_data, request.model, result.objectives);
  } else {
    measure = std::make_unique<SuiteMeasure>(*request.suite, result.objectives, result.keep);
    if (request.validation_suite)
      validation_measure =
          std::make_unique<SuiteMeasure>(*request.validation_suite, result.objectives, result.keep);
  }
  result.runs_per_evaluation = measure->runs();
  result.inputs = inputs_fingerprint(request, space, settings, result.objectives);

  // The output directory: a new one, or the run to resume.
  const std::filesystem::path history_file = request.out / "history.jsonl";
  const std::filesystem::path validation_file = request.out / "validation.jsonl";
  // One writer at a time (the bench's lock: a second tune, bench or sweep into DIR is refused).
  std::string lock_error;
  std::optional<experiment::DirectoryLock> lock =
      experiment::DirectoryLock::acquire(request.out, experiment::command_description(), lock_error);
  if (!lock) {
    err << lock_error << "\n";
    return std::nullopt;
  }
  std::error_code exists_error;
  if (std::filesystem::exists(history_file, exists_error) && !request.resume) {
    err << history_file.string()
        << ": error: already exists: continue it with --resume, or choose another --out\n";
    return std::nullopt;
  }
  HistoryFile memo, validation_memo;
  if (request.resume) {
    memo = read_history(history_file);
    validation_memo = read_history(validation_file);
    err << common::format(memo.diagnostics) << common::format(validation_memo.diagnostics);
    if (!memo.diagnostics.empty() || !validation_memo.diagnostics.empty()) return std::nullopt;
    for (const HistoryFile* h : {&memo, &validation_memo})
      for (const HistoryEntry& e : h->entries)
        if (e.inputs != result.inputs) {
          err << (h == &memo ? history_file : validation_file).string() << ": error: evaluation "
              << e.evaluation
              << " was made from other inputs (the rulebase, data, suite or a tuning option changed): "
                 "resume with the same command, or choose another --out\n";
          return std::nullopt;
        }
    if (memo.truncated_tail)
      err << history_file.string() << ": note: ignoring its truncated last line (an evaluation cut short)\n";
  }
  common::ensure_directory(request.out);
  lock->keep();  // history.jsonl is written from here on

  Pool pool(request.jobs);
  result.threads = pool.threads();
  Recorder recorder(space, *measure, result.objectives.size(), pool, std::move(memo.entries), history_file,
                    memo.truncated_tail ? std::optional(memo.complete_bytes) : std::nullopt, result.inputs);
  std::optional<Recorder> validator;
  if (validation_measure)
    validator.emplace(
        space, *validation_measure, result.objectives.size(), pool, std::move(validation_memo.entries),
        validation_file,
        validation_memo.truncated_tail ? std::optional(validation_memo.complete_bytes) : std::nullopt,
        result.inputs);

  if (!request.quiet) {
    std::string what = request.data ? std::to_string(request.data->rows) + " rows of " + request.data_file
                                    : std::to_string(measure->runs()) + " runs per evaluation (suite " +
                                          request.suite->name + ")";
    std::fprintf(
        stderr,
        "tune: %zu free parameters (%zu coordinates%s), %s; %s, population %zu, budget %zu, %u threads\n",
        space.free_count(), space.dimension(), space.mirrored() ? ", mirror-tied" : "", what.c_str(),
        settings.method.c_str(), settings.population, settings.budget, pool.threads());
  }
  Progress progress(settings.budget, request.quiet);
  std::size_t best = npos;  // the best training evaluation (one objective)
  double best_cost = std::numeric_limits<double>::infinity();
  std::size_t last_validated = npos;
  std::size_t since_improvement = 0;
  const auto best_text = [&]() -> std::string {
    if (result.objectives.size() > 1 || best == npos)
      return std::to_string(result.history.size()) + " evaluated";
    return short_number(result.history[best].objectives[0]) + " (start " +
           short_number(result.history[0].objectives[0]) + ")";
  };

  // Validation of one training evaluation; returns its validation cost (one objective).
  CostModel training{result.objectives, result.keep, {}};
  for (std::size_t k = 0; k < result.keep.size(); ++k)
    training.keep_column.push_back(result.objectives.size() + k);
  CostModel validation_costs = training;
  std::vector<std::vector<double>> history_costs;
  const auto validate = [&](std::size_t evaluation) {
    const std::vector<std::vector<double>> rows =
        validator->measure({result.history[evaluation].values}, {evaluation});
    ValidationCheck check{
        evaluation,
        std::vector<double>(rows[0].begin(), rows[0].begin() + static_cast<long>(result.objectives.size()))};
    result.validation.push_back(std::move(check));
    if (result.validation.size() == 1)  // the start's: the floors of --keep on the validation set
      for (std::size_t k = 0; k < result.keep.size(); ++k)
        validation_costs.keep[k].floor = rows[0][training.keep_column[k]];
    return validation_costs.costs(rows[0]);
  };

  const BatchFitness fitness = [&](const std::vector<std::vector<double>>& points) {
    std::vector<std::vector<double>> values;
    for (const std::vector<double>& p : points) values.push_back(space.decode(p));
    const std::vector<std::vector<double>> rows = recorder.measure(values);
    std::vector<std::vector<double>> costs;
    for (std::size_t i = 0; i < points.size(); ++i) {
      Evaluated e;
      e.values = std::move(values[i]);
      e.objectives.assign(rows[i].begin(), rows[i].begin() + static_cast<long>(result.objectives.size()));
      for (std::size_t m = result.objectives.size(); m < measure->names().size(); ++m)
        e.metrics.emplace_back(measure->names()[m], rows[i][m]);
      if (result.history.empty())  // the start: the floors of --keep
        for (std::size_t k = 0; k < result.keep.size(); ++k)
          result.keep[k].floor = training.keep[k].floor = rows[i][training.keep_column[k]];
      costs.push_back(training.costs(rows[i], &e.feasible));
      history_costs.push_back(costs.back());
      if (costs.back().size() == 1 && costs.back()[0] < best_cost) {
        best_cost = costs.back()[0];
        best = result.history.size();
      }
      result.history.push_back(std::move(e));
    }
    progress.update(recorder.count(), recorder.made(), best_text());
    return costs;
  };

  // After each generation: validate the best training candidate when it changed; stop after
  // `patience` checks without a better validation cost.
  double best_validation_cost = std::numeric_limits<double>::infinity();
  const GenerationHook hook = [&]() {
    if (!validator || result.objectives.size() > 1 || best == npos) return true;
    if (result.validation.empty()) {  // the start's, first
      const double cost = validate(0)[0];
      best_validation_cost = cost;
      result.best_validation = 0;
      last_validated = 0;
    }
    if (best == last_validated) return true;
    last_validated = best;
    const double cost = validate(best)[0];
    if (cost < best_validation_cost) {
      best_validation_cost = cost;
      result.best_validation = result.validation.size() - 1;
      since_improvement = 0;
    } else if (++since_improvement >= request.patience) {
      result.stopped_early = true;
      return false;
    }
    return true;
  };

  try {
    result.optimiser = run_optimiser(settings, space.start_unit(), fitness, hook);
    if (validator && result.objectives.size() == 1) hook();  // the last candidate gets its check
  } catch (const ResumeMismatch& mismatch) {
    progress.finish();
    err << history_file.string() << ": error: " << mismatch.message << "\n";
    return std::nullopt;
  }
  progress.finish();
  result.resumed = recorder.resumed();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const double search_seconds = progress.seconds();
  if (search_seconds > 0 && recorder.made() > 0) {
    result.evaluations_per_second = static_cast<double>(recorder.made()) / search_seconds;
    result.runs_per_second = result.evaluations_per_second * static_cast<double>(measure->runs());
  }

  // The result: the best candidate (by validation where there is one), or the Pareto front.
  if (result.objectives.size() == 1) {
    result.tuned = best;
    if (result.best_validation) {
      result.tuned = result.validation[*result.best_validation].evaluation;
      result.tuned_validation = result.validation[*result.best_validation].objectives;
    }
  } else {
    const std::vector<std::vector<double>>& costs = history_costs;
    std::vector<std::size_t> front;
    for (std::size_t i = 0; i < costs.size(); ++i) {
      bool keep = result.history[i].feasible;
      for (std::size_t j = 0; j < costs.size() && keep; ++j)
        keep = !dominates(costs[j], costs[i]) && !(j < i && costs[j] == costs[i]);
      if (keep) front.push_back(i);
    }
    // The knee: nearest to the ideal point with each objective scaled to the front's range.
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t i : front) {
      double d = 0.0;
      for (std::size_t k = 0; k < result.objectives.size(); ++k) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::size_t j : front) {
          lo = std::min(lo, costs[j][k]);
          hi = std::max(hi, costs[j][k]);
        }
        const double x = hi > lo ? (costs[i][k] - lo) / (hi - lo) : 0.0;
        d += x * x;
      }
      if (d < nearest) {
        nearest = d;
        result.tuned = i;
      }
    }
    const std::string ext(dsl::extension_of(request.format));
    for (std::size_t k = 0; k < front.size(); ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "pareto-%03zu", k + 1);
      result.pareto.push_back({front[k], std::string(name) + ext});
    }
    if (validator) {
      for (const ParetoMember& m : result.pareto) {
        validate(m.evaluation);
        result.pareto_validation.push_back(result.validation.back().objectives);
        if (m.evaluation == result.tuned) result.tuned_validation = result.validation.back().objectives;
      }
    }
  }
  recorder.sync();
  if (validator) validator->sync();

  // Coverage: proven gaps of the tuned rulebase where the start was covered.
  const fuzzy::EngineModel tuned_model = space.model_for(result.history[result.tuned].values);
  const std::optional<fuzzy::ExactCoverage> before = coverage_of(request.model, request.coverage_box_budget);
  const std::optional<fuzzy::ExactCoverage> after =
      result.tuned == result.start ? before : coverage_of(tuned_model, request.coverage_box_budget);
  if (before && after) {
    result.coverage_initial = summary_of(*before);
    result.coverage_tuned = summary_of(*after);
    for (const fuzzy::Box& box : after->uncovered) {
      std::vector<double> centre;
      for (const auto& r : box.ranges) centre.push_back(0.5 * (r.lo + r.hi));
      if (before->status_at(centre) == fuzzy::ExactCoverage::Node::Status::Covered)
        result.new_gaps.push_back(box);
    }
  }

  // The outputs.
  const detail::RunView view{request, result, space, tuned_model};
  result.tuned_file = "tuned" + std::string(dsl::extension_of(request.format));
  common::write_file_atomic(
      request.out / result.tuned_file,
      detail::rulebase_text(tuned_model, request.format, request, result, result.tuned));
  for (const ParetoMember& m : result.pareto)
    common::write_file_atomic(request.out / m.file,
                              detail::rulebase_text(space.model_for(result.history[m.evaluation].values),
                                                    request.format, request, result, m.evaluation));
  if (!result.pareto.empty())
    common::write_file_atomic(request.out / "pareto.jsonl", detail::pareto_jsonl(view));
  common::write_file_atomic(request.out / "tune.json", detail::tune_json(view));
  common::write_file_atomic(request.out / "report.html", detail::report_html(view));
  return result;
}

}  // namespace fuzzynav::tune
