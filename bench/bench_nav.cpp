// SPDX-License-Identifier: GPL-3.0-or-later
// The navigation layers' costs (issue 14, item 7): one scan into the occupancy grid (with the
// distance transform and the costs it changes), and one replan after a wall appears across the
// path, D* Lite's repair against A* searched afresh on the same grid in the same run (the peer:
// BM_Replan/astar; the ratio of the two is D* Lite's gain).
//
//   /work/bin/cpu build/bin/bench_nav
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "nav/occupancy_grid.hpp"
#include "nav/planner.hpp"
#include "nav/state.hpp"

using namespace fuzzynav::nav;

namespace {

// A 360-ray scan of 6 m taken at `pose` in the square room [0, side]^2 (its walls only): the
// distance to the wall each ray meets first, a hit when within range.
std::vector<RayReading> room_scan(const Pose& pose, double side, int rays, double range) {
  std::vector<RayReading> scan;
  for (int k = 0; k < rays; ++k) {
    const double body = -std::numbers::pi + 2.0 * std::numbers::pi * k / rays;
    const double a = pose.heading + body, dx = std::cos(a), dy = std::sin(a);
    double t = 1e300;
    if (dx > 1e-12) t = std::min(t, (side - pose.x) / dx);
    if (dx < -1e-12) t = std::min(t, -pose.x / dx);
    if (dy > 1e-12) t = std::min(t, (side - pose.y) / dy);
    if (dy < -1e-12) t = std::min(t, -pose.y / dy);
    scan.push_back(t <= range ? RayReading{body, t, true} : RayReading{body, range, false});
  }
  return scan;
}

MapSpec map_spec() {
  MapSpec spec;
  spec.enabled = true;
  spec.resolution = 0.1;
  return spec;
}

// One scan into a 30 m x 30 m grid (90 000 cells) with a robot driving along a 10 m room's wall:
// each iteration a scan from the next pose (4 cm on), then commit().
void BM_MapUpdate(benchmark::State& state) {
  const MapSpec spec = map_spec();
  OccupancyGrid grid(spec, {-10.0, -10.0}, {20.0, 20.0}, 0.29, 4.0);
  grid.set_goal_region({9.0, 9.0}, 0.3);
  std::vector<std::vector<RayReading>> scans;
  std::vector<Pose> poses;
  for (int i = 0; i < 200; ++i) {
    poses.push_back({1.0 + 0.04 * i, 1.0 + 0.02 * i, 0.3});
    scans.push_back(room_scan(poses.back(), 10.0, 360, 6.0));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    grid.integrate(poses[i], scans[i], 0.0);
    grid.commit();
    benchmark::DoNotOptimize(grid.changed_costs().size());
    i = (i + 1) % poses.size();
  }
  state.counters["rays/s"] =
      benchmark::Counter(360.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MapUpdate)->Unit(benchmark::kMicrosecond);

// A 30 m x 30 m grid, the robot at (2, 15), the target at (28, 15). Each iteration a 4 m wall
// appears across the path 6 m ahead (or disappears again: alternating), and the planner plans
// with the robot a cell further on. Argument 0: D* Lite, 1: A*.
void BM_Replan(benchmark::State& state) {
  const PlannerAlgorithm algorithm =
      state.range(0) == 0 ? PlannerAlgorithm::DStarLite : PlannerAlgorithm::AStar;
  state.SetLabel(algorithm == PlannerAlgorithm::DStarLite ? "dstar_lite" : "astar");
  const MapSpec spec = map_spec();
  OccupancyGrid grid(spec, {0.0, 0.0}, {30.0, 30.0}, 0.29, 4.0);
  const Point target{28.0, 15.0};
  grid.set_goal_region(target, 0.3);
  grid.commit();
  PlannerSpec planner_spec;
  planner_spec.enabled = true;
  planner_spec.algorithm = algorithm;
  Planner planner(grid, planner_spec, target);
  Point robot{2.0, 15.0};
  planner.update(robot);
  bool wall = false;
  long step = 0;
  for (auto _ : state) {
    state.PauseTiming();
    wall = !wall;
    const double x = robot.x + 6.0;
    for (double y = 13.0; y <= 17.0; y += 0.05) {
      const std::int32_t cell = grid.cell_of({x, y});
      if (cell >= 0) grid.set_occupied(cell, wall);
    }
    grid.commit();
    robot.x = 2.0 + 0.1 * static_cast<double>(++step % 100);
    state.ResumeTiming();
    benchmark::DoNotOptimize(planner.update(robot));
  }
  state.counters["expansions/plan"] =
      static_cast<double>(planner.expansions()) / static_cast<double>(state.iterations() + 1);
}
BENCHMARK(BM_Replan)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
