// SPDX-License-Identifier: GPL-3.0-or-later
// Loads a scenario with its vehicle and its FLL rulebase for the closed-loop tests, the way the
// commands do (apps/cmd_run.cpp) but without the apps layer: the rulebase through fuzzylite's
// importer and the bridge (fuzzy_engine/fuzzylite_bridge.hpp).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "fuzzy_engine/evaluator.hpp"
#include "fuzzy_engine/model.hpp"
#include "nav/navigator.hpp"
#include "sim/run.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"
#include "vehicle/params.hpp"

namespace fuzzynav::test {

struct LoadedRun {
  sim::Scenario scenario;
  vehicle::Params vehicle;
  fuzzy::EngineModel model;
  std::unique_ptr<sim::World> world;
  std::unique_ptr<fuzzy::Evaluator> navigator;  // the rulebase's evaluator
  std::unique_ptr<nav::Navigator> navigation;   // the paper's navigator unless another is given

  // A setup over this object's members (rebuild the world after changing the scenario's world).
  sim::RunSetup setup() const;
  void rebuild_world();
};

// Throws std::runtime_error with the diagnostics when something does not load. The rulebase is
// the scenario's; the navigator `navigator_file`'s (empty: the paper's).
LoadedRun load_run(const std::filesystem::path& scenario_file, const std::string& backend = "native",
                   const std::filesystem::path& navigator_file = {});

std::filesystem::path sim_data(const std::string& name);          // tests/sim/data/NAME
std::filesystem::path shipped_scenario(const std::string& name);  // scenarios/NAME

}  // namespace fuzzynav::test
