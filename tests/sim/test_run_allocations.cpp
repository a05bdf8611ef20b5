// SPDX-License-Identifier: GPL-3.0-or-later
// The step loop allocates nothing: this executable replaces the global operator new and counts
// the allocations made inside Simulation::run() (its own executable, so the replacement
// disturbs no other test).
#include <catch2/catch.hpp>

#include "../allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include "run_fixture.hpp"
#include "sim/run.hpp"

using fuzzynav::test::allocations_during;

using namespace fuzzynav;

TEST_CASE("the counter sees allocations (the test can fail)", "[allocations]") {
  CHECK(allocations_during([] { delete new int(3); }) == 1);
  struct alignas(64) Wide {  // over-aligned: the aligned operator new, counted too
    char bytes[64];
  };
  CHECK(allocations_during([] { delete new Wide; }) == 1);
}

TEST_CASE("the step loop allocates nothing (native engine, both controllers)", "[allocations]") {
  for (const auto controller : {sim::ControllerKind::Kinematic, sim::ControllerKind::Dynamic}) {
    for (const char* file : {"paper_labyrinth.json", "friction_patch.json"}) {
      auto loaded = test::load_run(test::shipped_scenario(file));
      loaded.scenario.controller = controller;
      loaded.scenario.sensors.noise_sigma = 0.01;  // the noise paths too
      loaded.scenario.localisation.heading_sigma = 0.01;
      sim::RunOptions options;
      options.regions = sim::regions_from_metadata(loaded.scenario);
      sim::Simulation simulation(loaded.setup(), options);
      const sim::RunResult* result = nullptr;
      INFO(file << " with the " << sim::name_of(controller) << " controller");
      CHECK(allocations_during([&] { result = &simulation.run(); }) == 0);
      CHECK(result->metrics.sim_time_s > 5.0);  // it really ran
    }
  }
  // A run with a collision (impacts, collision events) allocates nothing either.
  auto loaded = test::load_run(test::sim_data("wall_ahead.json"));
  sim::Simulation simulation(loaded.setup());
  const sim::RunResult* result = nullptr;
  CHECK(allocations_during([&] { result = &simulation.run(); }) == 0);
  CHECK(result->metrics.collisions >= 1);
}
