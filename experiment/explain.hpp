// SPDX-License-Identifier: GPL-3.0-or-later
// `fuzzynav explain RUN_DIR --at T`: why the robot did what it did at a moment of a run. The run
// is repeated from RUN_DIR/scenario.json (which `fuzzynav run` writes with the navigator it used,
// so the repeat is the same run: runs are deterministic) up to the navigation step at or before
// T (sim::RunOptions::stop_at), and the navigator's state at that step is read: the pose, every
// feature and the rulebase input it became, the rulebase's outputs, the rule trace, the mode and
// the sub-goal.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/model.hpp"
#include "nav/geometry.hpp"
#include "nav/state.hpp"

namespace fuzzynav::experiment {

struct ExplainedFeature {
  std::string feature;  // the catalogue's name ("goal_bearing", "sector", ...)
  std::string unit;
  std::string input;         // the rulebase input it computes
  double value = 0.0;        // the feature's raw value
  double input_value = 0.0;  // what the rulebase got (clamped to the input's range when the feature says so)
};

struct Explanation {
  std::string run_directory;
  double requested_time = 0.0;  // T
  double time = 0.0;            // the navigation step's (at or before T)
  double run_end = 0.0;         // the run's end (metrics.json sim_time_s)
  std::string navigator;        // its name
  std::string rulebase;         // its file
  nav::Pose pose;               // as the navigator saw it (localisation)
  double forward_speed = 0.0;
  double yaw_rate = 0.0;
  std::vector<ExplainedFeature> features;  // in the navigator file's order
  fuzzy::EngineModel model;                // the rulebase
  std::vector<double> inputs;              // the rulebase's inputs, model order
  std::vector<double> outputs;             // what the run's evaluator returned, model order
  fuzzy::Trace trace;                      // a fresh native evaluation at `inputs`
  std::vector<double> trace_outputs;       // its outputs (differ from `outputs` only by lock-previous state)
  nav::NavMode mode = nav::NavMode::Track;
  nav::Point goal;    // the sub-goal the rulebase steered for (the target without a planner)
  nav::Point target;  // the scenario's
  bool has_layers = false;
  nav::NavigatorStats stats;  // up to this step
  std::size_t path_points = 0;
  double path_length = 0.0;  // of the last planned path, m (0 without a planner)
};

// Repeats the run of `run_directory` up to the navigation step at or before `time`. Errors
// (printed to `err`, FILE: error: ... or FILE:LINE:COL: error: ...; then std::nullopt): no
// RUN_DIR/scenario.json, a scenario or navigator that no longer loads, `time` before 0 or after
// the run's end.
std::optional<Explanation> explain_run(const std::filesystem::path& run_directory, double time,
                                       std::ostream& err);

// What `fuzzynav explain` prints: the step, the pose, the navigator state and sub-goal, the
// features and their inputs, then the evaluation as `fuzzynav eval --trace` prints it.
std::string explanation_text(const Explanation& explanation);

// {"time", "inputs": {NAME: VALUE}, "outputs": {NAME: VALUE}, "rules": [...], "nav_state",
// "goal": {"x", "y"}, ...}: inputs and outputs by the rulebase's names, rules as `fuzzynav eval
// --trace --json` writes them (docs/navigation.md, "Why did it do that?").
std::string explanation_json(const Explanation& explanation);

}  // namespace fuzzynav::experiment
