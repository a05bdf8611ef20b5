// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/explain.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <exception>
#include <fstream>
#include <numbers>
#include <ostream>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "common/csv.hpp"
#include "experiment/prepared_run.hpp"
#include "experiment/trace_text.hpp"
#include "sim/run.hpp"

namespace fuzzynav::experiment {

namespace {

// metrics.json's sim_time_s, when the file is there and says it.
std::optional<double> recorded_end(const std::filesystem::path& directory) {
  std::ifstream in(directory / "metrics.json");
  if (!in) return std::nullopt;
  const nlohmann::json metrics = nlohmann::json::parse(in, nullptr, false);
  if (metrics.is_discarded() || !metrics.is_object() || !metrics.contains("sim_time_s") ||
      !metrics["sim_time_s"].is_number())
    return std::nullopt;
  return metrics["sim_time_s"].get<double>();
}

std::string feature_unit(nav::FeatureKind kind) {
  for (const nav::FeatureInfo& info : nav::feature_catalogue())
    if (info.kind == kind) return std::string(info.unit);
  return {};
}

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

nlohmann::ordered_json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

}  // namespace

namespace {

// Where the repeat and RUN_DIR/trace.csv disagree at the step `time` (a rulebase input the
// trace has a column for), as "NAME: trace.csv A, repeated B"; empty when they
// agree, when there is no trace.csv, or when it has no row at that time (a run written with
// --trace-every > 1 records some steps only). trace.csv writes 10 significant digits, so a
// difference beyond 1e-7 relative (and 1e-9 absolute) is a different run, not rounding.
std::string trace_mismatch(const std::filesystem::path& directory, double time,
                           const std::vector<std::pair<std::string, double>>& values) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(directory / "trace.csv", error)) return {};
  const common::CsvFile csv =
      common::read_csv_file(directory / "trace.csv", common::kMaxCsvFileBytes, "trace.csv");
  if (!csv.ok() || csv.rows.size() < 2) return {};
  const auto& header = csv.rows.front().cells;
  std::size_t time_column = header.size();
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c].text == "t") time_column = c;
  if (time_column == header.size()) return {};
  // The rulebase inputs' columns follow the vehicle's, which end with fz_left (sim/run_output.cpp
  // trace_columns); looking only there, an input named like a vehicle column ("speed") or a
  // later one ("mu") is compared with its own column.
  std::size_t first_input = header.size();
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c].text == "fz_left") first_input = c + 1;
  const std::size_t last_input = std::min(header.size(), first_input + values.size());
  const auto number = [](const std::string& text) -> std::optional<double> {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0') return std::nullopt;
    return v;
  };
  for (std::size_t r = 1; r < csv.rows.size(); ++r) {
    const auto& cells = csv.rows[r].cells;
    if (cells.size() != header.size()) continue;
    const std::optional<double> t = number(cells[time_column].text);
    if (!t || std::fabs(*t - time) > 1e-6) continue;
    for (const auto& [name, value] : values)
      for (std::size_t c = first_input; c < last_input; ++c) {
        if (header[c].text != name) continue;
        const std::optional<double> recorded = number(cells[c].text);
        if (!recorded || !std::isfinite(*recorded) || !std::isfinite(value)) continue;
        if (std::fabs(*recorded - value) > 1e-9 + 1e-7 * std::fabs(*recorded))
          return name + ": trace.csv " + cells[c].text + ", repeated " + shortest_number(value);
      }
    return {};
  }
  return {};
}

}  // namespace

std::optional<Explanation> explain_run(const std::filesystem::path& directory, double time,
                                       std::ostream& err) {
  const std::string dir = directory.string();
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) {
    err << dir
        << ": error: no such directory (expected a run directory written by `fuzzynav run --out DIR`)\n";
    return std::nullopt;
  }
  const std::filesystem::path scenario_path = directory / "scenario.json";
  if (!std::filesystem::is_regular_file(scenario_path, error)) {
    err << dir << ": error: no scenario.json: not a run directory written by `fuzzynav run --out DIR`\n";
    return std::nullopt;
  }
  const std::optional<double> end = recorded_end(directory);
  if (!std::isfinite(time) || time < 0.0) {
    err << dir << ": error: --at " << shortest_number(time) << " s is outside the run (it starts at 0 s"
        << (end ? " and ends at " + shortest_number(*end) + " s" : std::string()) << ")\n";
    return std::nullopt;
  }
  if (end && time > *end) {
    err << dir << ": error: --at " << shortest_number(time) << " s is after the run's end at "
        << shortest_number(*end) << " s (metrics.json sim_time_s)\n";
    return std::nullopt;
  }

  std::optional<PreparedRun> prepared = prepare_run(scenario_path.string(), {}, err);
  if (!prepared) return std::nullopt;
  sim::RunOptions options;
  options.record_trace = false;
  options.stop_at = time;
  sim::Simulation simulation(prepared->setup(), options);
  const sim::RunResult& result = simulation.run();
  if (result.metrics.end_reason != sim::EndReason::Stopped && time > result.metrics.sim_time_s) {
    // No metrics.json to check against before: the repeat ended first.
    err << dir << ": error: --at " << shortest_number(time) << " s is after the run's end at "
        << shortest_number(result.metrics.sim_time_s) << " s\n";
    return std::nullopt;
  }
  const nav::NavigatorState& state = simulation.navigator_state();
  const nav::Navigator& navigator = state.navigator();

  Explanation x;
  x.run_directory = dir;
  x.requested_time = time;
  x.time = state.time();
  x.run_end = end ? *end : result.metrics.sim_time_s;
  x.navigator = navigator.spec.name;
  x.rulebase = prepared->rulebase().path;
  x.pose = state.pose();
  x.forward_speed = state.forward_speed();
  x.yaw_rate = state.yaw_rate();
  const auto features = state.features();
  const auto inputs = state.inputs();
  for (std::size_t i = 0; i < navigator.features.size(); ++i) {
    const nav::BoundFeature& f = navigator.features[i];
    x.features.push_back({std::string(nav::name_of(f.kind)), feature_unit(f.kind),
                          navigator.input_names[f.input], features[i], inputs[f.input]});
  }
  x.model = *prepared->rulebase().model;
  x.inputs.assign(inputs.begin(), inputs.end());
  x.outputs.assign(state.outputs().begin(), state.outputs().end());
  try {
    const fuzzy::Engine engine = fuzzy::compile(x.model);
    fuzzy::Workspace workspace(engine);
    x.trace_outputs.resize(x.model.outputs.size());
    fuzzy::evaluate(engine, x.inputs, workspace, x.trace_outputs, x.trace);
  } catch (const std::exception& e) {
    err << x.rulebase << ": error: " << e.what() << "\n";
    return std::nullopt;
  }
  {
    // The repeat stands for the run only if it retraces it: a rulebase, vehicle or scenario file
    // edited since RUN_DIR was written (or a directory moved away from its files) gives another.
    // The rulebase inputs only: trace.csv's x, y are the true pose, the navigator's is localised.
    std::vector<std::pair<std::string, double>> values;
    for (std::size_t i = 0; i < x.model.inputs.size(); ++i)
      values.emplace_back(x.model.inputs[i].name, x.inputs[i]);
    const std::string mismatch = trace_mismatch(directory, x.time, values);
    if (!mismatch.empty()) {
      err << dir << ": error: repeating the run does not retrace " << (directory / "trace.csv").string()
          << " at " << shortest_number(x.time) << " s (" << mismatch
          << "): a file the run used (rulebase, navigator, vehicle, scenario) changed since the run was "
             "written; run it again\n";
      return std::nullopt;
    }
  }
  x.mode = state.mode();
  x.goal = state.goal();
  x.target = {prepared->scenario.target.x, prepared->scenario.target.y};
  x.has_layers = navigator.has_layers();
  x.stats = state.stats();
  const std::vector<nav::Point> path = state.path();
  x.path_points = path.size();
  for (std::size_t i = 1; i < path.size(); ++i) x.path_length += nav::distance(path[i - 1], path[i]);
  return x;
}

std::string explanation_text(const Explanation& x) {
  std::ostringstream out;
  out << "explain: " << x.run_directory << ", navigation step at " << format("%.3f", x.time) << " s";
  if (x.time != x.requested_time)
    out << " (the last at or before " << shortest_number(x.requested_time) << " s)";
  out << " of a " << format("%.2f", x.run_end) << " s run\n";
  out << "navigator " << x.navigator << ", rulebase " << x.rulebase << "\n";
  out << "pose: x " << format("%.3f", x.pose.x) << " m, y " << format("%.3f", x.pose.y) << " m, heading "
      << format("%.1f", x.pose.heading * 180.0 / std::numbers::pi) << " deg; forward speed "
      << format("%.3f", x.forward_speed) << " m/s, yaw rate " << format("%.3f", x.yaw_rate) << " rad/s\n";
  out << "navigator state: " << nav::name_of(x.mode) << "; goal (" << format("%.3f", x.goal.x) << ", "
      << format("%.3f", x.goal.y) << ")";
  if (x.goal.x != x.target.x || x.goal.y != x.target.y)
    out << " (sub-goal; target (" << format("%.3f", x.target.x) << ", " << format("%.3f", x.target.y) << "))";
  else
    out << " (the target)";
  out << "\n";
  if (x.has_layers)
    out << "layers so far: " << x.stats.replans << " replans, " << x.stats.recoveries << " recoveries, "
        << x.stats.map_cells_known << " map cells known; planned path " << x.path_points << " points, "
        << format("%.2f", x.path_length) << " m\n";
  out << "features -> rulebase inputs:\n";
  for (const ExplainedFeature& f : x.features) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-16s %12s %-5s -> %s = %s\n", f.feature.c_str(),
                  shortest_number(f.value).c_str(), f.unit.c_str(), f.input.c_str(),
                  shortest_number(f.input_value).c_str());
    out << line;
  }
  out << experiment::evaluation_text(x.model, x.outputs, &x.trace);
  for (std::size_t o = 0; o < x.outputs.size() && o < x.trace_outputs.size(); ++o)
    if (x.outputs[o] != x.trace_outputs[o] && !(std::isnan(x.outputs[o]) && std::isnan(x.trace_outputs[o])))
      out << "note: " << x.model.outputs[o].name << " = " << shortest_number(x.outputs[o])
          << " in the run; a fresh evaluation at these inputs gives " << shortest_number(x.trace_outputs[o])
          << " (the output keeps its previous value when no rule fires)\n";
  return out.str();
}

std::string explanation_json(const Explanation& x) {
  nlohmann::ordered_json doc;
  doc["time"] = x.time;
  doc["requested_time"] = x.requested_time;
  nlohmann::ordered_json inputs = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < x.model.inputs.size() && i < x.inputs.size(); ++i)
    inputs[x.model.inputs[i].name] = number_or_null(x.inputs[i]);
  doc["inputs"] = inputs;
  nlohmann::ordered_json outputs = nlohmann::ordered_json::object();
  for (std::size_t o = 0; o < x.model.outputs.size() && o < x.outputs.size(); ++o)
    outputs[x.model.outputs[o].name] = number_or_null(x.outputs[o]);
  doc["outputs"] = outputs;
  nlohmann::ordered_json rules = nlohmann::ordered_json::array();
  for (const fuzzy::RuleTrace& r : x.trace.rules) {
    const fuzzy::RuleBlock& block = x.model.rule_blocks[r.block];
    rules.push_back({{"block", block.name},
                     {"index", r.rule + 1},
                     {"rule", rule_text(x.model, block.rules[r.rule])},
                     {"activation", number_or_null(r.activation_degree)},
                     {"fired", r.fired}});
  }
  doc["rules"] = rules;
  doc["nav_state"] = std::string(nav::name_of(x.mode));
  doc["goal"] = {{"x", x.goal.x}, {"y", x.goal.y}};
  doc["target"] = {{"x", x.target.x}, {"y", x.target.y}};
  doc["pose"] = {{"x", x.pose.x}, {"y", x.pose.y}, {"heading", x.pose.heading}};
  doc["forward_speed"] = x.forward_speed;
  doc["yaw_rate"] = x.yaw_rate;
  nlohmann::ordered_json features = nlohmann::ordered_json::array();
  for (const ExplainedFeature& f : x.features)
    features.push_back({{"feature", f.feature},
                        {"unit", f.unit},
                        {"input", f.input},
                        {"value", number_or_null(f.value)},
                        {"input_value", number_or_null(f.input_value)}});
  doc["features"] = features;
  doc["navigator"] = x.navigator;
  doc["rulebase"] = x.rulebase;
  if (x.has_layers)
    doc["layers"] = {{"replans", x.stats.replans},
                     {"recoveries", x.stats.recoveries},
                     {"map_cells_known", x.stats.map_cells_known},
                     {"path_points", x.path_points},
                     {"path_length_m", x.path_length}};
  return doc.dump(2) + "\n";
}

}  // namespace fuzzynav::experiment
