// SPDX-License-Identifier: GPL-3.0-or-later
// What the navigation layers are for, in closed loop with the paper's rulebase unchanged
// (scenarios/navigators/planned.json): situations where the reactive navigator fails, and a
// target that cannot be reached. Real runs of the simulation; each a few seconds of CPU or less.
#include <catch2/catch.hpp>

#include <filesystem>
#include <memory>
#include <string>

#include "common/diagnostic.hpp"
#include "dsl/rulebase.hpp"
#include "nav/navigator.hpp"
#include "sim/generate_world.hpp"
#include "sim/run.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"
#include "vehicle/params_json.hpp"

using namespace fuzzynav;
namespace fs = std::filesystem;

namespace {

const fs::path kSource(FUZZYNAV_SOURCE_DIR);

struct Navigator {
  fuzzy::EngineModel model;
  std::unique_ptr<fuzzy::Evaluator> evaluator;
  nav::Navigator navigation;
};

// A shipped navigator (planned.json, paper.json) with its rulebase; `edit` changes its spec first.
Navigator navigator(const std::string& name, void (*edit)(nav::NavigatorSpec&) = nullptr) {
  nav::NavigatorLoad load = nav::load_navigator(kSource / "scenarios" / "navigators" / name);
  INFO(common::format(load.diagnostics));
  REQUIRE(load.ok());
  if (edit) edit(*load.spec);
  Navigator n;
  dsl::LoadResult rulebase = dsl::load_rulebase(load.spec->rulebase);
  REQUIRE(rulebase.model);
  n.model = std::move(*rulebase.model);
  n.evaluator = fuzzy::make_evaluator("native", n.model);
  nav::NavigatorBind bound = nav::bind_navigator(*load.spec, n.model, load.spec->rulebase);
  INFO(common::format(bound.diagnostics));
  REQUIRE(bound.navigator);
  n.navigation = std::move(*bound.navigator);
  return n;
}

sim::Metrics run(const sim::Scenario& scenario, const Navigator& n) {
  vehicle::Params params = vehicle::table_a1();
  if (!scenario.vehicle.empty()) {
    const vehicle::ParamsLoad load = vehicle::load_params_file(scenario.vehicle);
    REQUIRE(load.ok());
    params = *load.params;
  }
  params.time_step = scenario.timing.physics_step;
  const sim::World world(scenario);
  const sim::RunSetup setup{&scenario, &world, &params, n.evaluator.get(), &n.navigation};
  sim::RunOptions options;
  options.record_trace = false;
  return sim::run(setup, options).metrics;
}

sim::Scenario scenario(const std::string& name) {
  sim::ScenarioLoad load = sim::load_scenario(kSource / "tests" / "nav" / "data" / name);
  INFO(common::format(load.diagnostics));
  REQUIRE(load.scenario);
  return *load.scenario;
}

std::string outcome(const sim::Metrics& m) {
  return std::string(sim::name_of(m.end_reason)) + " at " + std::to_string(m.sim_time_s) + " s, " +
         std::to_string(m.collisions) + " collisions, " + std::to_string(m.recoveries) + " recoveries, " +
         std::to_string(m.final_distance_to_target_m) + " m from the target";
}

}  // namespace

TEST_CASE("a sealed target ends unreachable before the time limit", "[behaviour][unreachable]") {
  const sim::Scenario s = scenario("sealed_target.json");
  const Navigator planned = navigator("planned.json");
  const sim::Metrics m = run(s, planned);
  INFO(outcome(m));
  CHECK(m.end_reason == sim::EndReason::Unreachable);
  CHECK(m.sim_time_s < 0.5 * s.timing.time_limit);
  CHECK(m.collisions == 0);
  CHECK(m.map_cells_known > 1000);
  // The reactive navigator cannot tell: it runs until it is stuck or out of time.
  const sim::Metrics reactive = run(s, navigator("paper.json"));
  CHECK(reactive.end_reason != sim::EndReason::Unreachable);
}

TEST_CASE("recovery frees a robot facing a wall at the end of a dead-end corridor", "[behaviour][recovery]") {
  const sim::Scenario s = scenario("facing_a_wall.json");
  const sim::Metrics m = run(s, navigator("planned.json"));
  INFO(outcome(m));
  CHECK(m.reached_goal);
  CHECK(m.collisions == 0);
  CHECK(m.recoveries >= 1);
  // Without its recovery layer the same navigator stays there.
  const sim::Metrics without =
      run(s, navigator("planned.json", [](nav::NavigatorSpec& spec) { spec.recovery.enabled = false; }));
  INFO("without recovery: " << outcome(without));
  CHECK_FALSE(without.reached_goal);
}

TEST_CASE("a U-trap that catches the reactive navigator is finished", "[behaviour][u-trap]") {
  const sim::Scenario s = scenario("u_trap.json");
  const sim::Metrics reactive = run(s, navigator("paper.json"));
  INFO("reactive: " << outcome(reactive));
  CHECK_FALSE(reactive.reached_goal);
  const sim::Metrics m = run(s, navigator("planned.json"));
  INFO("planned: " << outcome(m));
  CHECK(m.reached_goal);
  CHECK(m.collisions == 0);
}

TEST_CASE("a perfect maze (dead ends everywhere) is finished", "[behaviour][maze]") {
  // Like the standard suite's maze-perfect group (seeds 101-115), another seed.
  sim::GeneratorRequest request;
  request.kind = sim::GeneratorKind::Maze;
  request.seed = 977;
  request.settings = {{"rows", 4}, {"cols", 4}, {"corridor_width", 1.6}, {"braid", 0.0}};
  sim::Scenario s = sim::generate_world(request).scenario;
  s.vehicle = (kSource / "scenarios" / "vehicles" / "robulab10.json").string();
  const sim::Metrics reactive = run(s, navigator("paper.json"));
  INFO("reactive: " << outcome(reactive));
  CHECK_FALSE(reactive.reached_goal);
  const sim::Metrics m = run(s, navigator("planned.json"));
  INFO("planned: " << outcome(m));
  CHECK(m.reached_goal);
  CHECK(m.collisions == 0);
  CHECK(m.replans >= 2);
}
