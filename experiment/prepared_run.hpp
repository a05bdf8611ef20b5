// SPDX-License-Identifier: GPL-3.0-or-later
// Preparing one run of a scenario (what `fuzzynav run`, `compare` and `explain` share): loading
// the scenario with the command line's overrides applied, its vehicle, navigator and rulebase
// (through the navigator loader), and building the world and the navigator's evaluator once.
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "experiment/navigator_loader.hpp"
#include "sim/run.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"
#include "vehicle/params.hpp"

namespace fuzzynav::experiment {

// What a command line may change in a scenario. The values are checked by the command (its
// usage errors); here an unknown name simply changes nothing.
struct RunOverrides {
  std::string controller;  // empty: the scenario's
  std::string rulebase;    // empty: the scenario's (or the navigator's)
  std::string navigator;   // empty: the scenario's (none: the paper's navigator)
  std::string vehicle;     // empty: the scenario's
  std::string engine;      // empty: the scenario's
  std::string integrator;  // empty: the scenario's
  std::optional<double> mu;
};

// Everything a run reads, loaded once; the world and the evaluator are shared by every run
// made from it (RunSetup points into this object, which must outlive the runs).
struct PreparedRun {
  sim::Scenario scenario;  // with the overrides applied (the resolved scenario)
  LoadedNavigator loaded;  // vehicle (time step from the scenario), rulebase, evaluator, binding
  std::unique_ptr<sim::World> world;
  std::vector<sim::Region> regions;

  const vehicle::Params& vehicle() const { return loaded.vehicle; }
  const LoadedRulebase& rulebase() const { return loaded.rulebase; }

  sim::RunSetup setup(const sim::Scenario* scenario = nullptr) const;
};

// Loads the scenario and applies the overrides, the rulebase by the precedence of
// choose_rulebase (reading the navigator files for their rulebases): std::nullopt after
// printing the diagnostics to `err`.
std::optional<sim::Scenario> load_resolved_scenario(const std::string& path, const RunOverrides& overrides,
                                                    std::ostream& err);

// The scenario plus its vehicle, rulebase, world and evaluator: std::nullopt after printing the
// reason to `err` (FILE:LINE:COL: error: ... where there is a position).
std::optional<PreparedRun> prepare_run(const std::string& scenario_path, const RunOverrides& overrides,
                                       std::ostream& err);

}  // namespace fuzzynav::experiment
