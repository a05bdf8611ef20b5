// SPDX-License-Identifier: GPL-3.0-or-later
#include "tune/suite_objective.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/diagnostic.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "sim/run_output.hpp"
#include "tune/parameters.hpp"

namespace fuzzynav::tune {

namespace {

constexpr std::string_view kRegionPrefix = "rms_center_deviation_m.";

// Fields of a record that identify the run rather than measure it.
bool identifies_run(std::string_view name) {
  return name == "world_index" || name == "seed" || name == "mu" || name == "optimal_path_length_m" ||
         name == "nominal_speed_mps" || name == "t_opt_s";
}

}  // namespace

std::vector<std::string> suite_metric_names(const SuiteSetup& setup) {
  std::vector<std::string> names;
  if (setup.worlds.empty() || setup.runs.empty()) return names;
  // A record of an empty run has every field a record has (regions aside).
  const std::string line = experiment::run_record_line(setup.worlds[setup.runs.front().world],
                                                       setup.runs.front(), sim::Metrics{}, setup.context);
  const nlohmann::ordered_json record = nlohmann::ordered_json::parse(line);
  for (const auto& [name, value] : record.items())
    if ((value.is_number() || value.is_boolean() || value.is_null()) && !sim::is_wall_clock_metric(name) &&
        !identifies_run(name) && name != "diverged_variable")
      names.push_back(name);
  for (const sim::SuiteWorld& world : setup.worlds)
    for (const sim::Region& region : sim::regions_from_metadata(world.scenario)) {
      const std::string name = std::string(kRegionPrefix) + region.name;
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  return names;
}

std::optional<std::string> check_suite_metric(const SuiteSetup& setup, std::string_view name) {
  if (sim::is_wall_clock_metric(name))
    return "'" + std::string(name) +
           "' depends on the computer's clock, not on the rulebase: it cannot be an objective";
  const std::vector<std::string> names = suite_metric_names(setup);
  if (std::find(names.begin(), names.end(), name) != names.end()) return std::nullopt;
  const std::string suggestion = common::closest_name(name, names);
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return "'" + std::string(name) + "' is not a metric of the suite's runs" +
         (suggestion.empty() ? "" : " (did you mean '" + suggestion + "'?)") + "; metrics: " + list;
}

SuiteObjective::SuiteObjective(const SuiteSetup& setup, std::vector<std::string> metrics)
    : setup_(&setup), metrics_(std::move(metrics)) {
  for (const std::string& m : metrics_)
    if (const auto why = check_suite_metric(setup, m)) throw TuneError(true, *why);
}

std::vector<std::vector<double>> SuiteObjective::evaluate(std::span<const fuzzy::EngineModel* const> models,
                                                          Pool& pool) const {
  const SuiteSetup& s = *setup_;
  const std::size_t runs = s.runs.size(), count = metrics_.size();
  std::vector<std::unique_ptr<fuzzy::Evaluator>> navigators;
  std::vector<experiment::BatchContext> contexts;
  navigators.reserve(models.size());
  contexts.reserve(models.size());
  for (const fuzzy::EngineModel* model : models) {
    navigators.push_back(fuzzy::make_evaluator(s.engine, *model));
    contexts.push_back(s.context);
    contexts.back().navigator = navigators.back().get();
  }
  // values[(candidate * runs + run) * count + metric]; NaN: null in that run's record.
  std::vector<double> values(models.size() * runs * count, std::numeric_limits<double>::quiet_NaN());
  pool.for_each(models.size() * runs, [&](std::size_t task, unsigned) {
    const std::size_t c = task / runs, r = task % runs;
    const experiment::BatchRun& run = s.runs[r];
    const sim::SuiteWorld& world = s.worlds[run.world];
    const sim::RunResult result = experiment::run_one(world, run, contexts[c], false);
    const nlohmann::json record =
        nlohmann::json::parse(experiment::run_record_line(world, run, result.metrics, contexts[c]));
    for (std::size_t m = 0; m < count; ++m) {
      const std::string& name = metrics_[m];
      double& out = values[task * count + m];
      const auto field = record.find(name);
      if (field != record.end() && field->is_number())
        out = field->get<double>();
      else if (field != record.end() && field->is_boolean())
        out = field->get<bool>() ? 1.0 : 0.0;
      if (name == "trip_time_s" && !result.metrics.reached_goal) out = world.scenario.timing.time_limit;
    }
  });
  std::vector<std::vector<double>> means(models.size(), std::vector<double>(count, 0.0));
  for (std::size_t c = 0; c < models.size(); ++c)
    for (std::size_t m = 0; m < count; ++m) {
      double sum = 0.0;
      std::size_t n = 0;
      for (std::size_t r = 0; r < runs; ++r) {  // in run order: the same bits at any --jobs
        const double v = values[(c * runs + r) * count + m];
        if (std::isnan(v)) continue;
        sum += v;
        ++n;
      }
      means[c][m] = n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
    }
  return means;
}

}  // namespace fuzzynav::tune
