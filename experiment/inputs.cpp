// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/inputs.hpp"

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "experiment/navigator_loader.hpp"
#include "vehicle/params_json.hpp"

namespace fuzzynav::experiment {

namespace {

std::string absolute(const std::string& path) {
  if (path.empty()) return path;
  std::error_code error;
  const std::filesystem::path resolved = std::filesystem::absolute(path, error);
  return (error ? std::filesystem::path(path) : resolved).lexically_normal().string();
}

}  // namespace

std::string fingerprint_inputs(std::string_view rulebase_text, const vehicle::Params& vehicle,
                               sim::EngineKind engine, const nav::Navigator& navigation) {
  nav::NavigatorSpec spec = navigation.spec;
  spec.rulebase.clear();  // the rulebase's bytes are above: its path does not matter
  return "rulebase\n" + std::string(rulebase_text) + "\nvehicle\n" +
         vehicle::params_to_json(vehicle, "vehicle") + "\nengine " + std::string(sim::name_of(engine)) +
         "\nnavigator\n" + nav::to_json_text(spec);
}

BatchContext make_context(const vehicle::Params& vehicle, const fuzzy::Evaluator& navigator,
                          const nav::Navigator& navigation, sim::EngineKind engine, double nominal_speed,
                          std::string fingerprint) {
  BatchContext c;
  c.vehicle = &vehicle;
  c.navigator = &navigator;
  c.navigation = &navigation;
  c.engine = engine;
  c.nominal_speed = nominal_speed;
  c.fingerprint_inputs = std::move(fingerprint);
  return c;
}

std::string RulebaseChoice::with(const nav::NavigatorSpec& navigator) const {
  return choose_rulebase(rulebase_flag, navigator_flag ? &navigator : nullptr, scenario_rulebase,
                         navigator_flag ? nullptr : &navigator);
}

std::string RulebaseChoice::overridden_by(const nav::NavigatorSpec& navigator) const {
  if (navigator.rulebase.empty()) return {};
  if (!rulebase_flag.empty()) return "--rulebase " + rulebase_flag;
  if (!navigator_flag && !scenario_rulebase.empty()) return "the scenario's rulebase " + scenario_rulebase;
  return {};
}

bool resolve_run_inputs(sim::Scenario& scenario, const RunInputs& o, std::ostream& err,
                        RulebaseChoice* choice) {
  for (const auto& [name, kind] : sim::engine_names())
    if (name == o.engine) scenario.engine = kind;
  for (const auto& [name, kind] : sim::integrator_names())
    if (name == o.integrator) scenario.timing.integrator = kind;
  // The navigator and the rulebase (docs/navigation.md: a flag beats a file, a rulebase beats a
  // navigator's rulebase).
  std::optional<nav::NavigatorSpec> flag_navigator, file_navigator;
  if (!o.navigator.empty()) {
    flag_navigator = read_navigator_or_report(o.navigator, err);
    if (!flag_navigator) return false;
    scenario.navigator = absolute(o.navigator);
  } else if (!scenario.navigator.empty() && scenario.rulebase.empty() && o.rulebase.empty()) {
    file_navigator = read_navigator_or_report(scenario.navigator, err);
    if (!file_navigator) return false;
  }
  if (choice) *choice = RulebaseChoice{absolute(o.rulebase), flag_navigator.has_value(), scenario.rulebase};
  scenario.rulebase = choose_rulebase(absolute(o.rulebase), flag_navigator ? &*flag_navigator : nullptr,
                                      scenario.rulebase, file_navigator ? &*file_navigator : nullptr);
  if (!o.vehicle.empty()) scenario.vehicle = absolute(o.vehicle);
  return true;
}

void apply_integrator(sim::SuiteWorlds& worlds, const BenchInputs& inputs) {
  if (!inputs.integrator) return;
  for (sim::SuiteWorld& world : worlds.worlds) world.scenario.timing.integrator = *inputs.integrator;
}

std::unique_ptr<BenchInputs> load_bench_inputs(const std::string& suite_path, const RunInputs& given,
                                               std::ostream& err) {
  auto inputs = std::make_unique<BenchInputs>();
  sim::SuiteLoad load = sim::load_suite(suite_path);
  err << dsl::format(load.diagnostics);
  if (!load.suite) return nullptr;
  inputs->suite = std::move(*load.suite);
  inputs->suite_path = absolute(suite_path);
  inputs->given = given;
  inputs->given.rulebase = absolute(given.rulebase);
  inputs->given.vehicle = absolute(given.vehicle);
  inputs->given.navigator = absolute(given.navigator);
  if (!given.vehicle.empty()) inputs->suite.vehicle = inputs->given.vehicle;
  inputs->vehicle_path = absolute(inputs->suite.vehicle);
  // The navigator and the rulebase (docs/navigation.md: a flag beats a file, a rulebase beats a
  // navigator's rulebase).
  std::optional<nav::NavigatorSpec> flag_navigator, file_navigator;
  if (!given.navigator.empty()) {
    flag_navigator = read_navigator_or_report(inputs->given.navigator, err);
    if (!flag_navigator) return nullptr;
    inputs->suite.navigator = inputs->given.navigator;
  } else if (!inputs->suite.navigator.empty() && inputs->suite.rulebase.empty() && given.rulebase.empty()) {
    file_navigator = read_navigator_or_report(inputs->suite.navigator, err);
    if (!file_navigator) return nullptr;
  }
  inputs->suite.rulebase =
      choose_rulebase(inputs->given.rulebase, flag_navigator ? &*flag_navigator : nullptr,
                      inputs->suite.rulebase, file_navigator ? &*file_navigator : nullptr);

  std::optional<LoadedNavigator> loaded =
      load_navigator({suite_path, "suite", inputs->suite.vehicle, inputs->suite.rulebase,
                      inputs->suite.navigator, given.engine},
                     err);
  if (!loaded) return nullptr;
  inputs->vehicle = std::move(loaded->vehicle);
  inputs->rulebase = std::move(loaded->rulebase);
  inputs->navigator = std::move(loaded->navigator);
  inputs->navigation = std::move(loaded->navigation);
  inputs->navigator_path = absolute(loaded->navigator_path);
  inputs->footprint = sim::footprint_of(inputs->vehicle);
  sim::EngineKind engine = sim::EngineKind::Native;
  for (const auto& [name, kind] : sim::engine_names())
    if (name == loaded->engine) engine = kind;
  // The rulebase's bytes as the loader read them (any format, byte for byte).
  inputs->context = make_context(
      inputs->vehicle, *inputs->navigator, *inputs->navigation, engine, inputs->suite.nominal_speed,
      fingerprint_inputs(inputs->rulebase.text, inputs->vehicle, engine, *inputs->navigation));
  for (const auto& [name, kind] : sim::integrator_names())
    if (name == given.integrator) inputs->integrator = kind;
  return inputs;
}

}  // namespace fuzzynav::experiment
