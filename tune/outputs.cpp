// SPDX-License-Identifier: GPL-3.0-or-later
// tuned.EXT, tune.json and pareto.jsonl (schemas: docs/tune.schema.json, docs/tune-pareto.schema.json).
#include <nlohmann/json.hpp>

#include <cmath>

#include "tune/detail/outputs.hpp"

namespace fuzzynav::tune::detail {

namespace {

using Json = nlohmann::ordered_json;

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json objective_values(const std::vector<ObjectiveSpec>& objectives, const std::vector<double>& values) {
  Json j = Json::object();
  for (std::size_t k = 0; k < objectives.size(); ++k) j[objectives[k].metric] = number(values[k]);
  return j;
}

Json cost(const TuneResult& r, const std::vector<double>& values) {
  if (r.objectives.size() == 1) return number(values[0]);
  Json a = Json::array();
  for (double v : values) a.push_back(number(v));
  return a;
}

Json named(const NamedValues& values) {
  Json j = Json::object();
  for (const auto& [n, v] : values) j[n] = number(v);
  return j;
}

Json coverage_json(const CoverageSummary& c) {
  Json j = Json::object();
  j["proven"] = c.proven;
  j["uncovered_fraction"] = c.uncovered_fraction;
  j["undecided_fraction"] = c.undecided_fraction;
  j["lowest_bound"] = c.lowest_bound;
  j["uncovered_boxes"] = c.uncovered_boxes;
  return j;
}

std::string shortest(double v) {
  Json j = v;
  return std::isfinite(v) ? j.dump() : "nan";
}

std::string costs_text(const TuneResult& r, const std::vector<double>& values) {
  std::string text;
  for (std::size_t k = 0; k < values.size(); ++k)
    text += (k ? ", " : "") + r.objectives[k].metric + " " + shortest(values[k]);
  return text;
}

}  // namespace

std::string objective_label(const ObjectiveSpec& o) {
  return o.metric + (o.maximize ? " (maximize)" : " (minimize)");
}

std::vector<ParameterRow> parameter_rows(const RunView& v) {
  std::vector<ParameterRow> rows;
  const std::vector<double>& tuned = v.result.history[v.result.tuned].values;
  for (std::size_t i = 0; i < v.space.parameters().size(); ++i) {
    if (!v.space.is_free(i)) continue;
    const Parameter& p = v.space.parameters()[i];
    rows.push_back({p.name, v.space.start_values()[i], tuned[i], p.lower, p.upper});
  }
  return rows;
}

std::string rulebase_text(const fuzzy::EngineModel& model, dsl::Format format, const TuneRequest& request,
                          const TuneResult& result, std::size_t evaluation) {
  const std::vector<double>& initial = result.history[result.start].objectives;
  const std::vector<double>& tuned = result.history[evaluation].objectives;
  fuzzy::EngineModel written = model;
  if (format == dsl::Format::Json) {
    Json properties = written.properties_json.empty() ? Json::object() : Json::parse(written.properties_json);
    Json tune = Json::object();
    tune["command"] = request.command;
    tune["seed"] = result.seed;
    tune["method"] = result.optimiser.method;
    tune["evaluations"] = result.history.size();
    tune["evaluation"] = evaluation;
    Json objectives = Json::array();
    for (const ObjectiveSpec& o : result.objectives)
      objectives.push_back({{"metric", o.metric}, {"direction", o.maximize ? "maximize" : "minimize"}});
    tune["objectives"] = objectives;
    tune["initial_cost"] = cost(result, initial);
    tune["cost"] = cost(result, tuned);
    properties["tune"] = tune;
    written.properties_json = properties.dump();
  }
  const dsl::WriteResult w = dsl::write_rulebase(written, format);
  if (!w.text) {
    std::string why;
    for (const auto& d : w.diagnostics)
      if (d.severity == common::Severity::Error) why += (why.empty() ? "" : "; ") + d.message;
    throw TuneError(
        false, "the tuned rulebase cannot be written as " + std::string(dsl::name_of(format)) + ": " + why);
  }
  if (format == dsl::Format::Json) return *w.text;
  const char* c = format == dsl::Format::Fis ? "% " : "# ";
  std::string header;
  header += std::string(c) + "Tuned by fuzzynav tune (docs/tuning.md) from " + request.rulebase + "\n";
  header += std::string(c) + "command: " + request.command + "\n";
  header += std::string(c) + "seed " + std::to_string(result.seed) + ", method " + result.optimiser.method +
            ", " + std::to_string(result.history.size()) + " evaluations; this is evaluation " +
            std::to_string(evaluation) + "\n";
  header += std::string(c) + "cost before: " + costs_text(result, initial) + "\n";
  header += std::string(c) + "cost after: " + costs_text(result, tuned) + "\n";
  return header + *w.text;
}

std::string tune_json(const RunView& v) {
  const TuneResult& r = v.result;
  const TuneRequest& q = v.request;
  Json j = Json::object();
  j["command"] = q.command;
  j["rulebase"] = q.rulebase;
  j["kind"] = r.kind;
  if (r.kind == "data")
    j["data"] = q.data_file;
  else
    j["suite"] = q.suite_file;
  j["validate"] = q.validation_file.empty() ? Json(nullptr) : Json(q.validation_file);
  j["method"] = r.optimiser.method;
  j["population"] = r.optimiser.population;
  j["seed"] = r.seed;
  j["budget"] = r.budget;
  j["evaluations"] = r.history.size();
  j["generations"] = r.optimiser.generations;
  j["stop_reason"] = r.optimiser.stop_reason;
  Json objectives = Json::array();
  for (const ObjectiveSpec& o : r.objectives)
    objectives.push_back({{"metric", o.metric}, {"direction", o.maximize ? "maximize" : "minimize"}});
  j["objectives"] = objectives;
  Json keep = Json::array();
  for (const KeptMetric& k : r.keep)
    keep.push_back({{"metric", k.metric},
                    {"floor", number(k.floor)},
                    {"direction", k.higher_is_better ? "at least" : "at most"}});
  j["keep"] = keep;
  j["tuned_feasible"] = r.history[r.tuned].feasible;
  j["initial_cost"] = cost(r, r.history[r.start].objectives);
  j["best_cost"] = cost(r, r.history[r.tuned].objectives);
  j["tuned_evaluation"] = r.tuned;
  j["tuned_file"] = r.tuned_file;
  j["initial_metrics"] = named(r.history[r.start].metrics);
  j["tuned_metrics"] = named(r.history[r.tuned].metrics);
  j["free_parameters"] = v.space.free_count();
  j["mirror"] = v.space.mirrored() ? Json(v.space.mirror_description()) : Json(nullptr);
  Json parameters = Json::array();
  for (const ParameterRow& p : parameter_rows(v))
    parameters.push_back({{"name", p.name},
                          {"initial", p.initial},
                          {"tuned", p.tuned},
                          {"lower", p.lower},
                          {"upper", p.upper}});
  j["parameters"] = parameters;
  if (!r.validation.empty() || r.tuned_validation) {
    Json val = Json::object();
    val["initial"] = r.validation.empty() ? Json(nullptr) : cost(r, r.validation.front().objectives);
    val["tuned"] = r.tuned_validation ? cost(r, *r.tuned_validation) : Json(nullptr);
    val["checks"] = r.validation.size();
    val["patience"] = q.patience;
    val["stopped_early"] = r.stopped_early;
    j["validation"] = val;
  }
  if (!r.pareto.empty()) {
    Json p = Json::object();
    p["file"] = "pareto.jsonl";
    p["members"] = r.pareto.size();
    j["pareto"] = p;
  }
  Json coverage = Json::object();
  coverage["threshold"] = r.coverage_initial.threshold;
  coverage["initial"] = coverage_json(r.coverage_initial);
  coverage["tuned"] = coverage_json(r.coverage_tuned);
  Json gaps = Json::array();
  for (const fuzzy::Box& box : r.new_gaps) {
    Json g = Json::object();
    for (std::size_t i = 0; i < box.ranges.size() && i < v.space.base().inputs.size(); ++i)
      g[v.space.base().inputs[i].name] = {box.ranges[i].lo, box.ranges[i].hi};
    gaps.push_back(g);
  }
  coverage["new_gaps"] = gaps;
  j["coverage"] = coverage;
  j["resumed_evaluations"] = r.resumed;
  j["inputs"] = r.inputs;
  Json timing = Json::object();
  timing["seconds"] = r.seconds;
  timing["evaluations_per_second"] = r.evaluations_per_second;
  if (r.runs_per_evaluation > 0) {
    timing["runs_per_evaluation"] = r.runs_per_evaluation;
    timing["runs_per_second"] = r.runs_per_second;
  }
  timing["threads"] = r.threads;
  j["timing"] = timing;
  return j.dump(2) + "\n";
}

std::string pareto_jsonl(const RunView& v) {
  const TuneResult& r = v.result;
  std::string text;
  for (std::size_t k = 0; k < r.pareto.size(); ++k) {
    const ParetoMember& m = r.pareto[k];
    Json line = Json::object();
    line["member"] = k + 1;
    line["evaluation"] = m.evaluation;
    line["objectives"] = objective_values(r.objectives, r.history[m.evaluation].objectives);
    line["metrics"] = named(r.history[m.evaluation].metrics);
    if (k < r.pareto_validation.size())
      line["validation"] = objective_values(r.objectives, r.pareto_validation[k]);
    line["rulebase"] = m.file;
    line["tuned"] = m.evaluation == r.tuned;
    text += line.dump() + "\n";
  }
  return text;
}

}  // namespace fuzzynav::tune::detail
