// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>

#include "common/detail/json.hpp"
#include "common/json.hpp"
#include "common/limits.hpp"
#include "common/text_file.hpp"
#include "experiment/detail/record_json.hpp"
#include "experiment/directory.hpp"
#include "experiment/navigator_loader.hpp"
#include "experiment/progress.hpp"
#include "experiment/sweep_report.hpp"
#include "experiment/usage_error.hpp"
#include "sim/generate_world.hpp"
#include "sim/output.hpp"
#include "sim/run_output.hpp"
#include "vehicle/params_json.hpp"

namespace fuzzynav::experiment {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct SweepNavigator {
  std::string rulebase_path;
  sim::EngineKind engine = sim::EngineKind::Native;
  LoadedNavigator loaded;
  std::string rulebase_bytes;  // the file as read, for the fingerprints
};

namespace {

std::string absolute(const std::string& path) {
  if (path.empty()) return path;
  std::error_code error;
  const fs::path resolved = fs::absolute(path, error);
  return (error ? fs::path(path) : resolved).lexically_normal().string();
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Json value_json(const SweepValue& value) {
  if (const double* number = std::get_if<double>(&value)) return *number;
  if (const bool* flag = std::get_if<bool>(&value)) return *flag;
  return std::get<std::string>(value);
}

const char* document_name(SweepDocument document) {
  switch (document) {
    case SweepDocument::Vehicle:
      return "the vehicle file";
    case SweepDocument::Navigator:
      return "the resolved navigator (fuzzynav run --dump-navigator)";
    case SweepDocument::Scenario:
      break;
  }
  return "the resolved scenario (fuzzynav run --dump-scenario)";
}

// "point 3 (x vehicle:/a+vehicle:/b = 0.1, /ground/mu = 0.45)"
std::string point_text(const std::vector<SweepOption>& options, const std::vector<std::size_t>& index,
                       std::size_t number) {
  std::string text = "point " + std::to_string(number) + " (";
  for (std::size_t i = 0; i < options.size(); ++i)
    text += (i ? ", " : "") + options[i].label() + " = " + value_text(options[i].list.values[index[i]]);
  return text + ")";
}

// Why `pointer` names nothing in `document`: the deepest part that exists, its members, and
// the closest one to the missing name.
std::string missing_member(const Json& document, const std::string& pointer) {
  std::string existing;
  const Json* at = &document;
  std::size_t start = 1;
  while (start <= pointer.size()) {
    const std::size_t end = std::min(pointer.find('/', start), pointer.size());
    std::string token = pointer.substr(start, end - start);
    for (std::size_t i = 0; (i = token.find('~', i)) != std::string::npos; ++i)
      token.replace(i, 2, token[i + 1] == '1' ? "/" : "~");
    if (at->is_object()) {
      if (!at->contains(token)) {
        std::vector<std::string> keys;
        for (const auto& item : at->items()) keys.push_back(item.key());
        std::string text = "there is no member \"" + token + "\" at " + (existing.empty() ? "/" : existing);
        const std::string suggestion = common::closest_name(token, keys);
        if (!suggestion.empty())
          text += "; did you mean " + common::json_pointer_join(existing, suggestion) + "?";
        else if (!keys.empty() && keys.size() <= 12) {
          text += " (it has";
          for (std::size_t k = 0; k < keys.size(); ++k) text += (k ? ", " : " ") + keys[k];
          text += ")";
        }
        return text;
      }
      at = &(*at)[token];
    } else if (at->is_array()) {
      std::size_t index = 0;
      const auto [p, error] = std::from_chars(token.data(), token.data() + token.size(), index);
      if (error != std::errc() || p != token.data() + token.size() || token.empty() ||
          (token.size() > 1 && token.front() == '0'))
        return (existing.empty() ? std::string("/") : existing) + " is an array: \"" + token +
               "\" is not an index";
      if (index >= at->size())
        return (existing.empty() ? std::string("/") : existing) + " has " + std::to_string(at->size()) +
               " elements: there is no element " + token;
      at = &(*at)[index];
    } else {
      return (existing.empty() ? std::string("/") : existing) + " is " +
             common::detail::describe_json_value(*at, false) + ", which has no members";
    }
    existing += "/" + pointer.substr(start, end - start);
    start = end + 1;
  }
  return "it names nothing";
}

// Sets (or scales) the value at `pointer`. Throws UsageError naming the option and pointer.
void apply(Json& document, const SweepOption& option, const SweepPointer& p, const SweepValue& value,
           const std::string& where) {
  const std::string context = option.flag() + " " + p.text();
  Json::json_pointer pointer;
  try {
    pointer = Json::json_pointer(p.pointer);
  } catch (const std::exception&) {
    throw UsageError(context + ": not a JSON pointer");
  }
  bool exists = false;
  try {
    exists = document.contains(pointer);
  } catch (const std::exception&) {
    exists = false;
  }
  if (!exists)
    throw UsageError(context + ": " + document_name(p.document) + where + " has no " + p.pointer + ": " +
                     missing_member(document, p.pointer));
  Json& target = document.at(pointer);
  const auto wrong_type = [&](const char* wanted) {
    std::string text = context + ": " + p.pointer + " is " +
                       common::detail::describe_json_value(target, false) + ", not " + wanted;
    if (target.is_object() && target.contains("value"))
      text += " (the value is at " + common::json_pointer_join(p.pointer, "value") + ")";
    throw UsageError(text);
  };
  if (option.mode == SweepMode::Scale) {
    if (!target.is_number()) wrong_type("a number: --scale multiplies a number");
    const double scaled = target.get<double>() * std::get<double>(value);
    if (!std::isfinite(scaled))
      throw UsageError(context + ": " + mu_text(target.get<double>()) + " x " + value_text(value) +
                       " is not a finite number");
    if (target.is_number_integer() && scaled == std::trunc(scaled) && std::abs(scaled) < 9.0e15)
      target = static_cast<std::int64_t>(scaled);
    else
      target = scaled;
    return;
  }
  if (target.is_null()) {
    target = value_json(value);
    return;
  }
  if (const double* number = std::get_if<double>(&value)) {
    if (!target.is_number()) wrong_type("a number");
    if (target.is_number_integer() && *number == std::trunc(*number) && std::abs(*number) < 9.0e15)
      target = static_cast<std::int64_t>(*number);
    else
      target = *number;
  } else if (const bool* flag = std::get_if<bool>(&value)) {
    if (!target.is_boolean()) wrong_type("true or false");
    target = *flag;
  } else {
    if (!target.is_string()) wrong_type("a string");
    target = std::get<std::string>(value);
  }
}

// The options' pointers (of `document`) that a diagnostic's JSON path falls under, for messages.
std::string responsible(const std::vector<SweepOption>& options, SweepDocument document,
                        const std::string& json_path) {
  std::string text;
  for (const SweepOption& option : options)
    for (const SweepPointer& p : option.pointers)
      if (p.document == document &&
          (json_path.rfind(p.pointer, 0) == 0 || p.pointer.rfind(json_path, 0) == 0))
        text += (text.empty() ? "" : ", ") + option.flag() + " " + p.text();
  return text;
}

std::string first_error(const std::vector<common::Diagnostic>& diagnostics, std::string* json_path) {
  for (const common::Diagnostic& d : diagnostics)
    if (d.severity == common::Severity::Error) {
      if (json_path) *json_path = d.json_path;
      return d.message + (d.json_path.empty() ? "" : " (at " + d.json_path + ")");
    }
  return "refused";
}

bool touches(const std::vector<SweepOption>& options, SweepDocument document) {
  for (const SweepOption& option : options)
    for (const SweepPointer& p : option.pointers)
      if (p.document == document) return true;
  return false;
}

}  // namespace

std::optional<SweepPlan> plan_sweep(const SweepRequest& q, std::ostream& err) {
  if (q.options.empty()) throw UsageError("give at least one --set or --scale option");
  check_sweep_options(q.options);
  for (const SweepOption& option : q.options)
    for (const SweepPointer& p : option.pointers) {
      if (p.document == SweepDocument::Navigator && p.pointer == "/rulebase")
        for (const SweepOption& other : q.options)
          for (const SweepPointer& r : other.pointers)
            if (r.document == SweepDocument::Scenario && r.pointer == "/rulebase")
              throw UsageError(option.flag() + " " + p.text() + " and " + other.flag() + " " + r.text() +
                               " both set the run's rulebase: give one of them");
      if (p.document == SweepDocument::Scenario && !q.mu.empty() &&
          (p.pointer == "/ground/mu" || p.pointer.rfind("/ground/mu/", 0) == 0 || p.pointer == "/ground"))
        throw UsageError(option.flag() + " " + p.text() +
                         " and --mu both set the floor's friction: give one of them");
    }
  for (double m : q.mu)
    if (!(m > 0.0 && m <= 2.0))
      throw UsageError("--mu must be a friction coefficient in (0, 2], got " + mu_text(m));
  SweepPlan plan;
  plan.options = q.options;
  plan.controllers = q.controllers.empty() ? std::vector<std::string>{"kinematic", "dynamic"} : q.controllers;
  plan.mu = q.mu;
  std::vector<sim::ControllerKind> kinds;
  for (const std::string& c : plan.controllers) {
    const std::optional<sim::ControllerKind> kind = controller_kind(c);
    if (!kind) throw UsageError("--controllers takes kinematic and/or dynamic, got '" + c + "'");
    kinds.push_back(*kind);
  }

  // The scenario as `fuzzynav run` resolves it, with the run inputs applied.
  plan.scenario_path = absolute(q.scenario);
  sim::ScenarioLoad load = sim::load_scenario(q.scenario);
  err << dsl::format(load.diagnostics);
  if (!load.scenario) return std::nullopt;
  plan.scenario_text = file_bytes(q.scenario);
  sim::Scenario base = std::move(*load.scenario);
  RulebaseChoice rulebase_choice;  // to choose again with a point's edited navigator
  if (!resolve_run_inputs(base, q.inputs, err, &rulebase_choice)) return std::nullopt;
  const Json base_json = Json::parse(sim::to_json_text(base));
  const bool scenario_swept = touches(q.options, SweepDocument::Scenario);
  const bool vehicle_swept = touches(q.options, SweepDocument::Vehicle);
  const bool navigator_swept = touches(q.options, SweepDocument::Navigator);

  // Files read once: vehicle documents by path, navigators by rulebase and engine, optimal
  // paths by geometry.
  std::map<std::string, Json> vehicle_documents;
  std::map<std::string, Json> navigator_documents;  // the resolved navigator (every default) by file
  std::map<std::string, std::shared_ptr<const vehicle::Params>> vehicles;  // by the file's text
  std::map<std::string, std::shared_ptr<const SweepNavigator>> navigators;
  std::map<std::string, std::pair<std::vector<sim::Vec2>, double>> optimal_paths;

  const std::vector<std::vector<std::size_t>> grid = sweep_grid(q.options);
  plan.points.reserve(grid.size());
  plan.worlds.reserve(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const std::vector<std::size_t>& index = grid[i];
    const std::string where = grid.size() > 1 ? " at " + point_text(q.options, index, i) : std::string();
    SweepPoint point;
    point.value_index = index;
    for (std::size_t o = 0; o < q.options.size(); ++o)
      point.values.push_back(q.options[o].list.values[index[o]]);

    // The scenario of the point.
    sim::Scenario scenario = base;
    Json document;
    if (scenario_swept) {
      document = base_json;
      for (std::size_t o = 0; o < q.options.size(); ++o)
        for (const SweepPointer& p : q.options[o].pointers)
          if (p.document == SweepDocument::Scenario) apply(document, q.options[o], p, point.values[o], where);
      sim::ScenarioLoad parsed = sim::parse_scenario(document.dump(2), q.scenario);
      if (!parsed.scenario) {
        std::string path;
        const std::string message = first_error(parsed.diagnostics, &path);
        const std::string who = responsible(q.options, SweepDocument::Scenario, path);
        throw UsageError((who.empty() ? std::string("the sweep") : who) + ":" + where +
                         " the scenario is refused: " + message);
      }
      scenario = std::move(*parsed.scenario);
    }

    // The vehicle of the point: its file (or Table A1) with the vehicle pointers set.
    const std::string vehicle_path = scenario.vehicle;
    auto document_it = vehicle_documents.find(vehicle_path);
    if (document_it == vehicle_documents.end()) {
      Json document;
      if (vehicle_path.empty()) {
        document =
            Json::parse(vehicle::params_to_json(vehicle::table_a1(), "RobuLab-10 (Table A1, built in)"));
      } else {
        const common::TextFile read =
            common::read_text_file(vehicle_path, common::kMaxTextFileBytes, "vehicle file");
        if (!read.ok()) {
          err << common::format(*read.error);
          return std::nullopt;
        }
        auto parsed = common::detail::parse_json<Json>(read.text, vehicle_path);
        if (!parsed.ok()) {
          err << common::format(*parsed.error);
          return std::nullopt;
        }
        document = std::move(*parsed.document);
      }
      document_it = vehicle_documents.emplace(vehicle_path, std::move(document)).first;
    }
    Json vehicle_document = document_it->second;
    if (vehicle_swept)
      for (std::size_t o = 0; o < q.options.size(); ++o)
        for (const SweepPointer& p : q.options[o].pointers)
          if (p.document == SweepDocument::Vehicle)
            apply(vehicle_document, q.options[o], p, point.values[o], where);
    // The navigator of the point: the resolved navigator file (or the paper's, built in) with the
    // navigator pointers set, read back through the navigator reader as `fuzzynav run` reads the
    // edited file (relative paths against the file's folder). Its rulebase is chosen again by
    // the precedence of docs/navigation.md, unless the point sets /rulebase itself.
    Json navigator_document;
    std::optional<nav::NavigatorSpec> navigator_spec;
    if (navigator_swept) {
      auto it = navigator_documents.find(scenario.navigator);
      if (it == navigator_documents.end()) {
        nav::NavigatorSpec spec = nav::paper_navigator();
        if (!scenario.navigator.empty()) {
          std::optional<nav::NavigatorSpec> read = read_navigator_or_report(scenario.navigator, err);
          if (!read) return std::nullopt;
          spec = std::move(*read);
        }
        it = navigator_documents.emplace(scenario.navigator, Json::parse(nav::to_json_text(spec))).first;
      }
      navigator_document = it->second;
      for (std::size_t o = 0; o < q.options.size(); ++o)
        for (const SweepPointer& p : q.options[o].pointers)
          if (p.document == SweepDocument::Navigator)
            apply(navigator_document, q.options[o], p, point.values[o], where);
      const std::string name =
          scenario.navigator.empty() ? std::string("the paper's navigator (built in)") : scenario.navigator;
      const fs::path folder =
          scenario.navigator.empty() ? fs::path() : fs::path(scenario.navigator).parent_path();
      nav::NavigatorLoad parsed = nav::parse_navigator(navigator_document.dump(2), name, folder);
      if (!parsed.ok()) {
        std::string path;
        const std::string message = first_error(parsed.diagnostics, &path);
        const std::string who = responsible(q.options, SweepDocument::Navigator, path);
        throw UsageError((who.empty() ? std::string("the sweep") : who) + ":" + where + " the navigator (" +
                         name + ") is refused: " + message);
      }
      navigator_spec = std::move(*parsed.spec);
      const std::string rulebase_setter = responsible(q.options, SweepDocument::Navigator, "/rulebase");
      if (!rulebase_setter.empty()) {
        const std::string before = rulebase_choice.overridden_by(*navigator_spec);
        if (!before.empty())
          throw UsageError(
              rulebase_setter + ": the run's rulebase is " + before +
              ", which comes before a navigator's (docs/navigation.md): sweep /rulebase instead");
      }
      if (scenario.rulebase == base.rulebase) scenario.rulebase = rulebase_choice.with(*navigator_spec);
    }
    // Every pointer with the value it got, in the order of the options.
    for (std::size_t o = 0; o < q.options.size(); ++o)
      for (const SweepPointer& p : q.options[o].pointers) {
        const Json& got = (p.document == SweepDocument::Vehicle     ? vehicle_document
                           : p.document == SweepDocument::Navigator ? navigator_document
                                                                    : document)
                              .at(Json::json_pointer(p.pointer));
        point.parameters.emplace_back(p.text(), got.is_number()    ? SweepValue(got.get<double>())
                                                : got.is_boolean() ? SweepValue(got.get<bool>())
                                                : got.is_string()  ? SweepValue(got.get<std::string>())
                                                                   : SweepValue(got.dump()));
      }
    const std::string vehicle_text = vehicle_document.dump(2);
    auto vehicle_it = vehicles.find(vehicle_text);
    if (vehicle_it == vehicles.end()) {
      const std::string name =
          vehicle_path.empty() ? std::string("the built-in vehicle (Table A1)") : vehicle_path;
      vehicle::ParamsLoad parsed = vehicle::parse_params(vehicle_text, name);
      if (!parsed.ok()) {
        if (!vehicle_swept) {  // the file itself is bad: invalid input
          err << common::format(parsed.diagnostics);
          return std::nullopt;
        }
        std::string path;
        const std::string message = first_error(parsed.diagnostics, &path);
        const std::string who = responsible(q.options, SweepDocument::Vehicle, path);
        throw UsageError((who.empty() ? std::string("the sweep") : who) + ":" + where + " the vehicle (" +
                         name + ") is refused: " + message);
      }
      parsed.params->time_step = scenario.timing.physics_step;  // as `fuzzynav run` sets it
      vehicle_it =
          vehicles.emplace(vehicle_text, std::make_shared<const vehicle::Params>(*parsed.params)).first;
    }
    point.vehicle = vehicle_it->second;

    // The navigator: the point's navigator, rulebase and engine, compiled once.
    const std::string navigator_key =
        scenario.rulebase + "|" + (navigator_spec ? nav::to_json_text(*navigator_spec) : scenario.navigator) +
        "|" + std::string(sim::name_of(scenario.engine));
    auto navigator_it = navigators.find(navigator_key);
    if (navigator_it == navigators.end()) {
      auto navigator = std::make_shared<SweepNavigator>();
      navigator->rulebase_path = scenario.rulebase;
      navigator->engine = scenario.engine;
      std::optional<LoadedNavigator> loaded = load_navigator(
          {q.scenario, "scenario", "", scenario.rulebase, scenario.navigator,
           std::string(sim::name_of(scenario.engine)), navigator_spec ? &*navigator_spec : nullptr},
          err);
      if (!loaded) return std::nullopt;
      navigator->loaded = std::move(*loaded);
      navigator->rulebase_bytes = file_bytes(navigator->loaded.rulebase.path);
      navigator_it = navigators.emplace(navigator_key, navigator).first;
      plan.navigators.push_back(navigator);
    }
    const SweepNavigator& navigator = *navigator_it->second;
    point.rulebase_path = navigator.rulebase_path;
    point.context = make_context(*point.vehicle, *navigator.loaded.navigator, *navigator.loaded.navigation,
                                 navigator.engine, sim::kNominalSpeed,
                                 fingerprint_inputs(navigator.rulebase_bytes, *point.vehicle,
                                                    navigator.engine, *navigator.loaded.navigation));

    // The world: the scenario with its optimal path (stored, or computed as a suite does).
    sim::SuiteWorld world;
    world.id = "point/" + std::to_string(i);
    world.index = i;
    world.group = "sweep";
    world.generator = "file";
    world.difficulty = "unrated";
    const sim::Footprint footprint = sim::footprint_of(*point.vehicle);
    Json geometry = Json::object();
    {
      const Json scenario_json = Json::parse(sim::to_json_text(scenario));
      for (const char* member : {"start", "target", "goal_radius", "walls", "obstacles", "metadata"})
        if (scenario_json.contains(member)) geometry[member] = scenario_json[member];
      geometry["footprint"] = {footprint.front, footprint.rear, footprint.half_width};
    }
    const std::string geometry_key = geometry.dump();
    auto path_it = optimal_paths.find(geometry_key);
    if (path_it == optimal_paths.end()) {
      std::pair<std::vector<sim::Vec2>, double> found;
      const std::optional<double> stored = sim::stored_optimal_path_length(scenario);
      const std::optional<sim::OptimalPath> path = sim::optimal_path(scenario, footprint);
      if (path) found.first = path->points;
      if (stored) {
        found.second = *stored;
      } else if (path) {
        found.second = std::round(path->length_m * 1000.0) / 1000.0;
      } else {
        err << q.scenario << ": error:" << where
            << " the robot has no path from the start to the target (the score needs the optimal path)\n";
        return std::nullopt;
      }
      path_it = optimal_paths.emplace(geometry_key, std::move(found)).first;
    }
    world.optimal_path = path_it->second.first;
    world.optimal_path_length_m = path_it->second.second;
    world.scenario = std::move(scenario);
    plan.worlds.push_back(std::move(world));
    plan.points.push_back(std::move(point));
  }

  // The runs, each with its point's context (the points no longer move).
  for (std::size_t i = 0; i < plan.points.size(); ++i)
    for (std::size_t c = 0; c < kinds.size(); ++c) {
      const std::vector<double> mus =
          plan.mu.empty() ? std::vector<double>{plan.worlds[i].scenario.ground.mu} : plan.mu;
      for (double m : mus)
        plan.runs.push_back(
            {i, kinds[c], m, run_key(plan.worlds[i].id, plan.controllers[c], m), &plan.points[i].context});
    }
  return plan;
}

std::string sweep_record_line(const SweepPlan& plan, const BatchRun& run, const sim::Metrics& metrics) {
  const SweepPoint& point = plan.points[run.world];
  const detail::RecordJson record =
      detail::record_object(plan.worlds[run.world], run, metrics, point.context);
  Json line = Json::object();
  Json values = Json::array();
  for (const SweepValue& v : point.values) values.push_back(value_json(v));
  line["point"] = std::move(values);
  Json parameters = Json::object();
  for (const auto& [pointer, value] : point.parameters) parameters[pointer] = value_json(value);
  line["parameters"] = std::move(parameters);
  line["controller"] = record["controller"];
  line["mu"] = record["mu"];
  for (const sim::MetricField& field : sim::metric_fields(metrics))
    if (field.name != "controller") line[field.name] = record[field.name];
  for (const char* name : {"success", "score", "optimal_path_length_m", "nominal_speed_mps", "t_opt_s",
                           "world", "world_index", "group", "generator", "difficulty", "seed", "fingerprint"})
    line[name] = record[name];
  return detail::record_text(line);
}

std::string sweep_manifest_json(const SweepRequest& q, const SweepPlan& plan) {
  Json j = Json::object();
  j["kind"] = "sweep";
  j["scenario"] = plan.scenario_path;
  j["scenario_fingerprint"] = hex16(fnv1a64(plan.scenario_text));
  Json options = Json::array();
  for (const SweepOption& o : q.options) options.push_back({{"flag", o.flag()}, {"value", o.text}});
  j["options"] = std::move(options);
  j["controllers"] = plan.controllers;
  j["mu"] = plan.mu.empty() ? Json(nullptr) : Json(plan.mu);
  j["mu_log"] = q.mu_log;
  const auto or_null = [](const std::string& s) { return s.empty() ? Json(nullptr) : Json(s); };
  j["rulebase"] = or_null(absolute(q.inputs.rulebase));
  j["vehicle"] = or_null(absolute(q.inputs.vehicle));
  j["engine"] = or_null(q.inputs.engine);
  j["integrator"] = or_null(q.inputs.integrator);
  j["navigator"] = or_null(absolute(q.inputs.navigator));
  j["points"] = plan.points.size();
  j["runs"] = plan.runs.size();
  return j.dump(2) + "\n";
}

std::optional<SweepRequest> read_sweep_manifest(const fs::path& directory, std::string& error) {
  const fs::path file = directory / "sweep.json";
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    error =
        file.string() + ": error: missing: " + directory.string() + " is not the output of fuzzynav sweep";
    return std::nullopt;
  }
  const common::TextFile read = common::read_text_file(file, common::kMaxTextFileBytes, "sweep manifest");
  if (!read.ok()) {
    error = common::format(*read.error);
    while (!error.empty() && error.back() == '\n') error.pop_back();
    return std::nullopt;
  }
  const auto parsed = common::detail::parse_json<nlohmann::json>(read.text, file.string());
  if (!parsed.ok()) {
    error = common::format(*parsed.error);
    while (!error.empty() && error.back() == '\n') error.pop_back();
    return std::nullopt;
  }
  const nlohmann::json& j = *parsed.document;
  SweepRequest q;
  try {
    if (!j.is_object() || j.value("kind", "") != "sweep") throw std::runtime_error("not a sweep manifest");
    q.scenario = j.at("scenario").get<std::string>();
    for (const auto& o : j.at("options")) {
      const std::string flag = o.at("flag").get<std::string>();
      if (flag != "--set" && flag != "--scale") throw std::runtime_error("an option's flag is " + flag);
      q.options.push_back(parse_sweep_option(o.at("value").get<std::string>(),
                                             flag == "--set" ? SweepMode::Set : SweepMode::Scale));
    }
    q.controllers = j.at("controllers").get<std::vector<std::string>>();
    if (!j.at("mu").is_null()) q.mu = j.at("mu").get<std::vector<double>>();
    q.mu_log = j.value("mu_log", false);
    const auto text = [&](const char* name) {
      return j.contains(name) && !j.at(name).is_null() ? j.at(name).get<std::string>() : std::string();
    };
    q.inputs.rulebase = text("rulebase");
    q.inputs.vehicle = text("vehicle");
    q.inputs.engine = text("engine");
    q.inputs.integrator = text("integrator");
    q.inputs.navigator = text("navigator");
  } catch (const UsageError& e) {
    error = file.string() + ": error: not a sweep manifest (" + e.what() + ")";
    return std::nullopt;
  } catch (const std::exception& e) {
    std::string what = e.what();
    if (const std::size_t bracket = what.find("] ");
        what.rfind("[json.exception", 0) == 0 && bracket != std::string::npos)
      what = what.substr(bracket + 2);
    error = file.string() + ": error: not a sweep manifest (" + what + ")";
    return std::nullopt;
  }
  return q;
}

std::optional<SweepOutcome> run_sweep(const SweepRequest& q, std::ostream& err) {
  const auto start = std::chrono::steady_clock::now();
  const unsigned jobs = std::max(1u, q.jobs);
  std::optional<SweepPlan> plan = plan_sweep(q, err);
  if (!plan) return std::nullopt;
  const std::string manifest = sweep_manifest_json(q, *plan);

  const fs::path& out = q.out;
  const fs::path runs_file = out / "runs.jsonl";
  std::string lock_error;
  std::optional<DirectoryLock> lock = DirectoryLock::acquire(out, command_description(), lock_error);
  if (!lock) {
    err << lock_error << "\n";
    return std::nullopt;
  }
  std::error_code ec;
  if (fs::exists(runs_file, ec) && !q.resume) {
    lock->keep();
    err << runs_file.string()
        << ": error: already exists: continue it with --resume, or choose another --out\n";
    return std::nullopt;
  }
  RunsFile existing;
  if (q.resume) {
    lock->keep();
    existing = read_runs(runs_file);
    err << dsl::format(existing.diagnostics);
    if (!existing.diagnostics.empty()) return std::nullopt;
    if (!existing.records.empty() || fs::exists(out / "sweep.json", ec)) {
      const common::TextFile previous =
          common::read_text_file(out / "sweep.json", common::kMaxTextFileBytes, "sweep manifest");
      if (!previous.ok()) {
        err << common::format(*previous.error);
        return std::nullopt;
      }
      if (previous.text != manifest) {
        err << (out / "sweep.json").string()
            << ": error: these runs were made by another sweep (other options, controllers, mu, inputs or "
               "another version of the scenario): choose another --out\n";
        return std::nullopt;
      }
    }
    if (existing.truncated_tail)
      err << runs_file.string()
          << ": note: ignoring its truncated last line (a run cut short); it is run again\n";
    if (existing.duplicates > 0)
      err << runs_file.string() << ": note: " << existing.duplicates
          << " line(s) repeat a run with the same results: kept once\n";
  }
  std::map<std::string, const BatchRun*> planned;
  for (const BatchRun& run : plan->runs) planned[run.key] = &run;
  std::set<std::string> done;
  std::vector<RunRecord> records;
  for (const RunRecord& r : existing.records) {
    const auto found = planned.find(r.key());
    if (found == planned.end()) {
      err << runs_file.string() << ": error: run " << r.key()
          << " is not a run of this sweep: choose another --out\n";
      return std::nullopt;
    }
    const BatchRun& run = *found->second;
    if (r.fingerprint != run_fingerprint(plan->worlds[run.world], run, *run.context)) {
      err << runs_file.string() << ": error: run " << r.key()
          << " was made from other inputs (the scenario, rulebase or vehicle changed): choose another "
             "--out\n";
      return std::nullopt;
    }
    done.insert(r.key());
    records.push_back(r);
  }
  std::vector<BatchRun> to_run;
  for (const BatchRun& run : plan->runs)
    if (!done.count(run.key)) to_run.push_back(run);

  lock->keep();
  // At once, not with the command's output set: a sweep killed midway is resumed from this
  // manifest and the appended runs.jsonl.
  sim::write_file_atomic(out / "sweep.json", manifest, sim::Publish::Now);
  err << "sweep: " << q.scenario << ": " << plan->points.size() << " points, " << plan->runs.size() << " runs"
      << (records.empty() ? std::string() : ", " + std::to_string(records.size()) + " already done") << ", "
      << jobs << " threads\n"
      << std::flush;
  SweepOutcome outcome;
  outcome.resumed_runs = records.size();
  {
    if (existing.duplicates > 0) {
      // The kept records without their repeats, in place at once (a kill from now on leaves a
      // file without them), before the appender opens it.
      sort_records(records);
      sim::write_file_atomic(runs_file, records_text(records), sim::Publish::Now);
    }
    RunsAppender appender(runs_file, existing.truncated_tail && existing.duplicates == 0
                                         ? std::optional(existing.complete_bytes)
                                         : std::nullopt);
    Progress progress("sweep", to_run.size(), q.quiet);
    run_batch(plan->worlds, to_run, plan->points.front().context, jobs,
              [&](std::size_t i, const sim::RunResult& result) {
                const std::string line = sweep_record_line(*plan, to_run[i], result.metrics);
                appender.append(line);
                std::string error;
                std::optional<RunRecord> record = parse_run_record(line, error);
                if (!record) throw std::logic_error("a sweep record does not read back: " + error);
                progress.finished(record->success);
                records.push_back(std::move(*record));
              });
    appender.sync();
  }
  sort_records(records);
  sim::write_file_atomic(runs_file, records_text(records));
  write_sweep_outputs(out, *plan, records);
  outcome.records = std::move(records);
  outcome.points = plan->points.size();
  outcome.new_runs = to_run.size();
  outcome.threads = jobs;
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace fuzzynav::experiment
