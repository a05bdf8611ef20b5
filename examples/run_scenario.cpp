// SPDX-License-Identifier: GPL-3.0-or-later
// docs/library.md, "Run a scenario": the closed loop (sensors -> fuzzy navigator -> controller
// -> vehicle) of a scenario file, as `fuzzynav run` does it, without the output files.
//
//   run_scenario SCENARIO     (e.g. share/fuzzynav/scenarios/paper_labyrinth.json)
#include <cstdio>
#include <iostream>
#include <optional>

#include <experiment/navigator_loader.hpp>
#include <sim/run.hpp>
#include <sim/scenario.hpp>
#include <sim/world.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: run_scenario SCENARIO\n");
    return 2;
  }
  namespace sim = fuzzynav::sim;
  // The scenario (its rulebase, vehicle and navigator paths resolve against its folder).
  sim::ScenarioLoad load = sim::load_scenario(argv[1]);
  std::cerr << fuzzynav::dsl::format(load.diagnostics);
  if (!load.scenario) return 1;
  const sim::Scenario& scenario = *load.scenario;

  // The vehicle, the navigator and its rulebase, bound and compiled (errors printed to cerr).
  std::optional<fuzzynav::experiment::LoadedNavigator> loaded = fuzzynav::experiment::load_navigator(
      {argv[1], "scenario", scenario.vehicle, scenario.rulebase, scenario.navigator, "native"}, std::cerr);
  if (!loaded) return 1;
  loaded->vehicle.time_step = scenario.timing.physics_step;
  const sim::World world(scenario);

  sim::RunSetup setup;
  setup.scenario = &scenario;
  setup.world = &world;
  setup.vehicle = &loaded->vehicle;
  setup.navigator = loaded->navigator.get();
  setup.navigation = loaded->navigation.get();
  sim::RunOptions options;
  options.record_trace = false;
  const sim::RunResult result = sim::run(setup, options);
  const sim::Metrics& m = result.metrics;
  std::printf("%s: %s, trip %.2f s, path %.2f m, %ld collisions, min clearance %.3f m\n", argv[1],
              std::string(sim::name_of(m.end_reason)).c_str(), m.trip_time_s, m.path_length_m, m.collisions,
              m.min_clearance_m);
  return m.reached_goal ? 0 : 1;
}
