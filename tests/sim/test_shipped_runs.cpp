// SPDX-License-Identifier: GPL-3.0-or-later
// Every shipped scenario reaches its goal with the dynamic controller: real closed-loop runs,
// one test case per scenario so that ctest runs them in parallel.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>

#include "run_fixture.hpp"
#include "sim/run.hpp"

using namespace fuzzynav;
using namespace fuzzynav::sim;

namespace {

const std::set<std::string> kCovered{"cluttered_room.json", "friction_patch.json", "paper_labyrinth.json",
                                     "paper_s_bend_low_mu.json", "slope_ramp.json"};

void reaches_goal(const std::string& file) {
  auto loaded = test::load_run(test::shipped_scenario(file));
  loaded.scenario.controller = ControllerKind::Dynamic;
  RunOptions options;
  options.regions = regions_from_metadata(loaded.scenario);
  const Metrics m = run(loaded.setup(), options).metrics;
  INFO(file << ": " << name_of(m.end_reason) << " at " << m.sim_time_s << " s, "
            << m.final_distance_to_target_m << " m from the target");
  CHECK(m.reached_goal);
  CHECK(m.end_reason == EndReason::GoalReached);
  CHECK(m.collisions == 0);
  CHECK(m.controller_faults == 0);
  CHECK(m.navigator_undefined == 0);
  CHECK(m.trip_time_s < loaded.scenario.timing.time_limit);
}

}  // namespace

TEST_CASE("every shipped scenario has a goal-reaching test", "[shipped][run]") {
  std::set<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(test::shipped_scenario("")))
    if (entry.is_regular_file() && entry.path().extension() == ".json") files.insert(entry.path().filename());
  CHECK(files == kCovered);
}

TEST_CASE("shipped run: paper_labyrinth reaches its goal with the dynamic controller", "[shipped][run]") {
  reaches_goal("paper_labyrinth.json");
}
TEST_CASE("shipped run: paper_s_bend_low_mu reaches its goal with the dynamic controller", "[shipped][run]") {
  reaches_goal("paper_s_bend_low_mu.json");
}
TEST_CASE("shipped run: friction_patch reaches its goal with the dynamic controller", "[shipped][run]") {
  reaches_goal("friction_patch.json");
}
TEST_CASE("shipped run: slope_ramp reaches its goal with the dynamic controller", "[shipped][run]") {
  reaches_goal("slope_ramp.json");
}
TEST_CASE("shipped run: cluttered_room reaches its goal with the dynamic controller", "[shipped][run]") {
  reaches_goal("cluttered_room.json");
}
