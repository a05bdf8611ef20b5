// SPDX-License-Identifier: GPL-3.0-or-later
// What `fuzzynav run` and `fuzzynav compare` share (and later `bench`): loading a scenario
// with the command-line overrides, its vehicle and its rulebase (through the rulebase loader
// seam), and building the world and the navigator's evaluator once.
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/navigator_loader.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "sim/run.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"
#include "vehicle/params.hpp"

namespace fuzzynav::app {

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

// Checks the override values (UsageError for a bad flag value: unknown controller, engine or
// integrator, mu not in (0, 2]).
void check_overrides(const RunOverrides& overrides);

// Loads the scenario and applies the overrides, the rulebase by the precedence of
// choose_rulebase (reading the navigator files for their rulebases): std::nullopt after
// printing the diagnostics to `err`.
std::optional<sim::Scenario> load_resolved_scenario(const std::string& path, const RunOverrides& overrides,
                                                    std::ostream& err);

// The scenario plus its vehicle, rulebase, world and evaluator: std::nullopt after printing the
// reason to `err` (FILE:LINE:COL: error: ... where there is a position).
std::optional<PreparedRun> prepare_run(const std::string& scenario_path, const RunOverrides& overrides,
                                       std::ostream& err);

// A one-line summary of a run's outcome, e.g.
// "goal_reached at 41.25 s: path 40.61 m, 0 collisions, min clearance 0.312 m".
std::string outcome_line(const sim::Metrics& metrics);

}  // namespace fuzzynav::app
