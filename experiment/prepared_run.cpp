// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/prepared_run.hpp"

#include <ostream>
#include <utility>

#include "dsl/diagnostic.hpp"
#include "experiment/inputs.hpp"

namespace fuzzynav::experiment {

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
  // Engine, integrator, navigator, rulebase and vehicle as sweep and bench resolve them.
  if (!resolve_run_inputs(scenario, {o.rulebase, o.navigator, o.vehicle, o.engine, o.integrator}, err))
    return std::nullopt;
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
