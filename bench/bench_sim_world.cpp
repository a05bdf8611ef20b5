// SPDX-License-Identifier: GPL-3.0-or-later
// Costs of the world queries the closed loop makes: the four sensor sectors every navigation
// period (50 ms) and a footprint contact query every physics step (1 ms), on the paper
// labyrinth, with the robot moving along the corridor's centre line at 1 m/s.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <iostream>

#include "sim/scenario.hpp"
#include "sim/sensors.hpp"
#include "sim/world.hpp"

using namespace fuzzynav::sim;

namespace {
const Scenario& labyrinth() {
  static const Scenario scenario = [] {
    ScenarioLoad load = load_scenario(std::string(FUZZYNAV_SOURCE_DIR) + "/scenarios/paper_labyrinth.json");
    if (!load.scenario) {
      std::cerr << fuzzynav::dsl::format(load.diagnostics);
      std::exit(1);
    }
    return *load.scenario;
  }();
  return scenario;
}

// Poses every `step` metres along the labyrinth's centre line (heading along each leg).
std::vector<Pose2> path(double step) {
  // metadata.corridor_centre_line of scenarios/paper_labyrinth.json, from the start to the target.
  const std::vector<Vec2> line{{1.2, 1}, {15, 1}, {19, 5}, {25, 5}, {28, 8}, {35.5, 8}};
  std::vector<Pose2> poses;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec2 d = line[i + 1] - line[i];
    const double heading = std::atan2(d.y, d.x);
    for (double s = 0; s < length(d); s += step) {
      const Vec2 p = line[i] + (s / length(d)) * d;
      // A slight weave, so the footprint is not always square to the walls.
      poses.push_back({p.x, p.y, heading + 0.2 * std::sin(0.7 * double(poses.size()) * step)});
    }
  }
  return poses;
}

// The robot's side 5 mm into a wall: the case the impact model asks about.
std::vector<Pose2> touching_path(double step) {
  std::vector<Pose2> poses;
  const Footprint footprint;
  for (double x = 1.0; x < 13.0; x += step) poses.push_back({x, 2.0 - footprint.half_width + 0.005, 0.0});
  return poses;
}

void BM_SensorsRead(benchmark::State& state) {
  const World world(labyrinth());
  SensorSetup setup = labyrinth().sensors;
  setup.rays_per_sector = static_cast<int>(state.range(0));
  RangeSensors sensors(world, setup, Footprint{});
  const std::vector<Pose2> poses = path(0.05);  // 1 m/s x 50 ms
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sensors.read(poses[i]));
    i = (i + 1) % poses.size();
  }
  state.counters["rays"] = double(4 * setup.rays_per_sector);
  state.counters["index_queries_per_read"] = double(sensors.index_queries()) / double(state.iterations());
}
BENCHMARK(BM_SensorsRead)->Arg(1)->Arg(7)->Arg(15)->Arg(31);

void BM_CastRayDirect(benchmark::State& state) {
  const World world(labyrinth());
  const std::vector<Pose2> poses = path(0.05);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(world.cast_ray(poses[i].position(), unit_vector(poses[i].heading), 2.3));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_CastRayDirect);

template <bool kTouching>
void BM_ContactsLocal(benchmark::State& state) {
  const World world(labyrinth());
  const Footprint footprint;
  LocalQuery local(world, footprint.bounding_radius(), 0.1);
  const std::vector<Pose2> poses = kTouching ? touching_path(0.001) : path(0.001);  // 1 m/s x 1 ms
  std::vector<Contact> contacts;
  std::size_t i = 0, total = 0;
  for (auto _ : state) {
    world.contacts(poses[i], footprint, local.near(poses[i].position()), contacts);
    total += contacts.size();
    i = (i + 1) % poses.size();
  }
  state.counters["contacts_per_query"] = double(total) / double(state.iterations());
}
BENCHMARK(BM_ContactsLocal<false>)->Name("BM_ContactsLocal/free");
BENCHMARK(BM_ContactsLocal<true>)->Name("BM_ContactsLocal/touching");

void BM_ContactsDirect(benchmark::State& state) {
  const World world(labyrinth());
  const Footprint footprint;
  const std::vector<Pose2> poses = path(0.001);
  std::vector<Contact> contacts;
  std::size_t i = 0;
  for (auto _ : state) {
    world.contacts(poses[i], footprint, contacts);
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_ContactsDirect);

void BM_ClearanceLocal(benchmark::State& state) {
  const World world(labyrinth());
  const Footprint footprint;
  LocalQuery local(world, footprint.bounding_radius() + 1.0, 0.25);
  const std::vector<Pose2> poses = path(0.05);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(world.clearance(poses[i], footprint, 1.0, local.near(poses[i].position())));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_ClearanceLocal);

void BM_GroundAt(benchmark::State& state) {
  ScenarioLoad load = load_scenario(std::string(FUZZYNAV_SOURCE_DIR) + "/scenarios/slope_ramp.json");
  const World world(*load.scenario);
  const std::vector<Pose2> poses = path(0.001);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(world.ground_at(poses[i].position()));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_GroundAt);

}  // namespace

BENCHMARK_MAIN();
