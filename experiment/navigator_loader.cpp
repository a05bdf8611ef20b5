// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/navigator_loader.hpp"

#include <ostream>

#include "dsl/diagnostic.hpp"
#include "fuzzy_engine/engine.hpp"
#include "vehicle/params_json.hpp"

namespace fuzzynav::experiment {

std::optional<nav::NavigatorSpec> read_navigator_or_report(const std::string& path, std::ostream& err) {
  nav::NavigatorLoad load = nav::load_navigator(path);
  err << common::format(load.diagnostics);
  if (!load.ok()) return std::nullopt;
  return std::move(*load.spec);
}

std::string choose_rulebase(const std::string& rulebase_flag, const nav::NavigatorSpec* navigator_flag,
                            const std::string& file_rulebase, const nav::NavigatorSpec* file_navigator) {
  if (!rulebase_flag.empty()) return rulebase_flag;
  if (navigator_flag && !navigator_flag->rulebase.empty()) return navigator_flag->rulebase;
  if (!file_rulebase.empty()) return file_rulebase;
  if (file_navigator && !file_navigator->rulebase.empty()) return file_navigator->rulebase;
  return {};
}

std::optional<LoadedNavigator> load_navigator(const NavigatorSources& sources, std::ostream& err) {
  LoadedNavigator n;
  if (sources.vehicle.empty()) {
    n.vehicle = vehicle::table_a1();
  } else {
    const vehicle::ParamsLoad load = vehicle::load_params_file(sources.vehicle);
    err << dsl::format(load.diagnostics);
    if (!load.ok()) return std::nullopt;
    n.vehicle = *load.params;
  }

  nav::NavigatorSpec spec = nav::paper_navigator();
  if (sources.spec) {
    spec = *sources.spec;
    n.navigator_path = sources.navigator;
  } else if (!sources.navigator.empty()) {
    std::optional<nav::NavigatorSpec> read = read_navigator_or_report(sources.navigator, err);
    if (!read) return std::nullopt;
    spec = std::move(*read);
    n.navigator_path = sources.navigator;
  }
  const std::string rulebase_path = sources.rulebase.empty() ? spec.rulebase : sources.rulebase;
  if (rulebase_path.empty()) {
    err << sources.origin << ": error: the " << sources.origin_kind
        << (sources.navigator.empty() ? " names no rulebase" : " and its navigator name no rulebase")
        << "; give one with --rulebase FILE\n";
    return std::nullopt;
  }
  n.engine = sources.engine.empty() ? "native" : sources.engine;
  // The native evaluator compiles the model itself: no separate check compile for it.
  std::optional<LoadedRulebase> rulebase =
      load_rulebase_or_report(rulebase_path, err, /*compile_check=*/n.engine != "native");
  if (!rulebase) return std::nullopt;
  n.rulebase = std::move(*rulebase);
  nav::NavigatorBind bound = nav::bind_navigator(spec, *n.rulebase.model, n.rulebase.path);
  if (!bound.navigator) {
    if (sources.navigator.empty() && !sources.spec) {
      // The built-in navigator has no file to point into: one message naming what it needs.
      auto names = [](const auto& variables) {
        std::string list;
        for (const auto& v : variables) list += (list.empty() ? "" : ", ") + v.name;
        return list.empty() ? std::string("none") : list;
      };
      err << n.rulebase.path
          << ": error: the paper's navigator (the default) computes the six inputs course, proximityFwd, "
             "proximityBck, proximityRgt, proximityLft, motion and commands the outputs speed and yawrate; "
             "this rulebase has the inputs "
          << names(n.rulebase.model->inputs) << " and the outputs " << names(n.rulebase.model->outputs)
          << ": give a navigator for it with --navigator FILE (docs/navigation.md)\n";
      return std::nullopt;
    }
    err << common::format(bound.diagnostics);
    return std::nullopt;
  }
  n.navigation = std::make_unique<nav::Navigator>(std::move(*bound.navigator));
  try {
    n.navigator = fuzzy::make_evaluator(
        n.engine, *n.rulebase.model,
        n.rulebase.format == "fll" ? std::string_view(n.rulebase.text) : std::string_view());
  } catch (const fuzzy::CompileError& e) {
    // What load_rulebase_or_report's check compile would have said.
    dsl::Diagnostic d;
    d.file = n.rulebase.path;
    d.message = e.what();
    err << dsl::format(d);
    return std::nullopt;
  } catch (const std::exception& e) {
    err << n.rulebase.path << ": error: the " << n.engine
        << " engine cannot evaluate this rulebase: " << e.what() << "\n";
    return std::nullopt;
  }
  return n;
}

}  // namespace fuzzynav::experiment
