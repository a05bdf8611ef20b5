// SPDX-License-Identifier: GPL-3.0-or-later
// What `fuzzynav run`, `compare` and `explain` share: checking the command line's overrides
// and preparing the run (experiment/prepared_run.hpp), the one-line outcome.
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/navigator_loader.hpp"
#include "experiment/prepared_run.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "sim/run.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"
#include "vehicle/params.hpp"

namespace fuzzynav::app {

// The run preparation lives in the experiment library (experiment/prepared_run.hpp).
using experiment::PreparedRun;
using experiment::RunOverrides;

// Checks the override values (UsageError for a bad flag value: unknown controller, engine or
// integrator, mu not in (0, 2]).
void check_overrides(const RunOverrides& overrides);

// check_overrides, then experiment::load_resolved_scenario.
// Loads the scenario and applies the overrides, the rulebase by the precedence of
// choose_rulebase (reading the navigator files for their rulebases): std::nullopt after
// printing the diagnostics to `err`.
std::optional<sim::Scenario> load_resolved_scenario(const std::string& path, const RunOverrides& overrides,
                                                    std::ostream& err);

// check_overrides, then experiment::prepare_run.
// The scenario plus its vehicle, rulebase, world and evaluator: std::nullopt after printing the
// reason to `err` (FILE:LINE:COL: error: ... where there is a position).
std::optional<PreparedRun> prepare_run(const std::string& scenario_path, const RunOverrides& overrides,
                                       std::ostream& err);

// A one-line summary of a run's outcome, e.g.
// "goal_reached at 41.25 s: path 40.61 m, 0 collisions, min clearance 0.312 m".
std::string outcome_line(const sim::Metrics& metrics);

}  // namespace fuzzynav::app
