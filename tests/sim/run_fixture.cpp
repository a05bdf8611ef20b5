// SPDX-License-Identifier: GPL-3.0-or-later
#include "run_fixture.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dsl/diagnostic.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"
#include "vehicle/params_json.hpp"

namespace fuzzynav::test {

sim::RunSetup LoadedRun::setup() const {
  sim::RunSetup s;
  s.scenario = &scenario;
  s.world = world.get();
  s.vehicle = &vehicle;
  s.navigator = navigator.get();
  s.navigation = navigation.get();
  return s;
}

void LoadedRun::rebuild_world() { world = std::make_unique<sim::World>(scenario); }

LoadedRun load_run(const std::filesystem::path& scenario_file, const std::string& backend,
                   const std::filesystem::path& navigator_file) {
  LoadedRun run;
  sim::ScenarioLoad load = sim::load_scenario(scenario_file);
  if (!load.scenario) throw std::runtime_error(dsl::format(load.diagnostics));
  run.scenario = std::move(*load.scenario);
  if (run.scenario.vehicle.empty()) {
    run.vehicle = vehicle::table_a1();
  } else {
    const vehicle::ParamsLoad params = vehicle::load_params_file(run.scenario.vehicle);
    if (!params.ok()) throw std::runtime_error(dsl::format(params.diagnostics));
    run.vehicle = *params.params;
  }
  run.vehicle.time_step = run.scenario.timing.physics_step;
  std::ifstream in(run.scenario.rulebase, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + run.scenario.rulebase);
  std::ostringstream text;
  text << in.rdbuf();
  const fuzzy::FuzzyliteEngine engine = fuzzy::fuzzylite_from_fll(text.str(), run.scenario.rulebase);
  run.model = fuzzy::model_from_fuzzylite(*engine);
  nav::NavigatorSpec spec = nav::paper_navigator();
  if (!navigator_file.empty()) {
    nav::NavigatorLoad read = nav::load_navigator(navigator_file);
    if (!read.ok()) throw std::runtime_error(common::format(read.diagnostics));
    spec = std::move(*read.spec);
  }
  nav::NavigatorBind bound = nav::bind_navigator(spec, run.model, run.scenario.rulebase);
  if (!bound.navigator) throw std::runtime_error(common::format(bound.diagnostics));
  run.navigation = std::make_unique<nav::Navigator>(std::move(*bound.navigator));
  run.navigator = fuzzy::make_evaluator(backend, run.model, text.str());
  run.rebuild_world();
  return run;
}

std::filesystem::path sim_data(const std::string& name) {
  return std::filesystem::path(FUZZYNAV_SOURCE_DIR) / "tests" / "sim" / "data" / name;
}

std::filesystem::path shipped_scenario(const std::string& name) {
  return std::filesystem::path(FUZZYNAV_SOURCE_DIR) / "scenarios" / name;
}

}  // namespace fuzzynav::test
