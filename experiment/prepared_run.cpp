#include "experiment/prepared_run.hpp"

#include <filesystem>
#include <ostream>
#include <system_error>
#include <utility>

#include "dsl/diagnostic.hpp"

namespace fuzzynav::experiment {

namespace {

// As given, made absolute (the resolved scenario is written elsewhere than it was read).
std::string absolute_path(const std::string& path) {
  if (path.empty()) return path;
  std::error_code error;
  const std::filesystem::path result = std::filesystem::absolute(path, error);
  return (error ? std::filesystem::path(path) : result).lexically_normal().string();
}

}  // namespace

sim::RunSetup PreparedRun::setup(const sim::Scenario* with) const {
  sim::RunSetup s;
  s.scenario = with != nullptr ? with : &scenario;
  s.world = world.get();
  s.vehicle = &loaded.vehicle;
  s.navigator = loaded.navigator.get();
  s.navigation = loaded.navigation.get();
  return s;
}

std::optional<sim::Scenario> load_resolved_scenario(const std::string& path, const RunOverrides& o,
                                                    std::ostream& err) {
  sim::ScenarioLoad load = sim::load_scenario(path);
  err << dsl::format(load.diagnostics);
  if (!load.scenario) return std::nullopt;
  sim::Scenario scenario = std::move(*load.scenario);
  for (const auto& [name, kind] : sim::controller_names())
    if (name == o.controller) scenario.controller = kind;
  for (const auto& [name, kind] : sim::engine_names())
    if (name == o.engine) scenario.engine = kind;
  for (const auto& [name, kind] : sim::integrator_names())
    if (name == o.integrator) scenario.timing.integrator = kind;
  // The navigator and the rulebase (docs/navigation.md: a flag beats a file, a rulebase beats
  // a navigator's rulebase).
  std::optional<nav::NavigatorSpec> flag_navigator, file_navigator;
  if (!o.navigator.empty()) {
    flag_navigator = read_navigator_or_report(o.navigator, err);
    if (!flag_navigator) return std::nullopt;
    scenario.navigator = absolute_path(o.navigator);
  } else if (!scenario.navigator.empty() && scenario.rulebase.empty() && o.rulebase.empty()) {
    file_navigator = read_navigator_or_report(scenario.navigator, err);
    if (!file_navigator) return std::nullopt;
  }
  scenario.rulebase = choose_rulebase(o.rulebase.empty() ? std::string() : absolute_path(o.rulebase),
                                      flag_navigator ? &*flag_navigator : nullptr, scenario.rulebase,
                                      file_navigator ? &*file_navigator : nullptr);
  if (!o.vehicle.empty()) scenario.vehicle = absolute_path(o.vehicle);
  if (o.mu) sim::apply_mu_override(scenario, *o.mu);
  return scenario;
}

std::optional<PreparedRun> prepare_run(const std::string& scenario_path, const RunOverrides& o,
                                       std::ostream& err) {
  std::optional<sim::Scenario> scenario = load_resolved_scenario(scenario_path, o, err);
  if (!scenario) return std::nullopt;
  PreparedRun p;
  p.scenario = std::move(*scenario);
  std::optional<LoadedNavigator> loaded =
      load_navigator({scenario_path, "scenario", p.scenario.vehicle, p.scenario.rulebase,
                      p.scenario.navigator, std::string(sim::name_of(p.scenario.engine))},
                     err);
  if (!loaded) return std::nullopt;
  p.loaded = std::move(*loaded);
  p.loaded.vehicle.time_step = p.scenario.timing.physics_step;
  p.world = std::make_unique<sim::World>(p.scenario);
  // A start inside a solid or a target inside an obstacle: refused here, where the vehicle's
  // footprint is known, at the scenario's `start` / `target`.
  const auto placement = sim::placement_errors(p.scenario, *p.world, sim::footprint_of(p.loaded.vehicle));
  for (const sim::PlacementError& e : placement)
    err << dsl::format(sim::scenario_error_at(scenario_path, e.pointer, e.message));
  if (!placement.empty()) return std::nullopt;
  p.regions = sim::regions_from_metadata(p.scenario);
  return p;
}

}  // namespace fuzzynav::experiment
