// SPDX-License-Identifier: GPL-3.0-or-later
// The planner (nav/planner.hpp) on grids whose answers are known: path costs against closed-form
// octile lengths, D* Lite repaired after map changes against a fresh A*, the sub-goal at the
// look-ahead, no path to a sealed target.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "nav/occupancy_grid.hpp"
#include "nav/planner.hpp"

using namespace fuzzynav::nav;
using Catch::Detail::Approx;

namespace {

constexpr double kSqrt2 = 1.4142135623730951;
// The planner counts a diagonal step as 1.4142 cells (whole-number costs, nav/planner.hpp), so a
// path's cost is off the closed form by at most (sqrt(2) - 1.4142) / sqrt(2) = 9.6e-6 relative.
constexpr double kSum = 1e-5;
// Two searches over the same whole-number costs agree exactly (up to the division by kUnit).
constexpr double kExact = 1e-12;

double octile(int dx, int dy) {
  dx = std::abs(dx), dy = std::abs(dy);
  return std::max(dx, dy) - std::min(dx, dy) + kSqrt2 * std::min(dx, dy);
}

struct Grid {
  MapSpec spec;
  std::unique_ptr<OccupancyGrid> grid;
  Grid(int width, int height, double inflation = 0.0) {
    spec.enabled = true;
    spec.resolution = 0.1;
    spec.clearance = 0.0;
    grid = std::make_unique<OccupancyGrid>(spec, Point{0.0, 0.0}, Point{width * 0.1, height * 0.1}, inflation,
                                           0.0);
  }
  Point centre(int i, int j) const { return {(i + 0.5) * 0.1, (j + 0.5) * 0.1}; }
  std::int32_t cell(int i, int j) const { return j * grid->width() + i; }
  void wall(int i, int from_j, int to_j) {
    for (int j = from_j; j <= to_j; ++j) grid->set_occupied(cell(i, j), true);
  }
};

PlannerSpec planner_spec(PlannerAlgorithm algorithm) {
  PlannerSpec s;
  s.enabled = true;
  s.algorithm = algorithm;
  s.lookahead = 1.0;
  return s;
}

}  // namespace

TEST_CASE("planner: on an empty grid the path costs the octile distance", "[planner]") {
  for (const auto algorithm : {PlannerAlgorithm::DStarLite, PlannerAlgorithm::AStar}) {
    Grid g(50, 50);
    const Point target = g.centre(40, 20);
    g.grid->set_goal_region(target, 0.01);  // the target's cell only
    g.grid->commit();
    Planner planner(*g.grid, planner_spec(algorithm), target);
    REQUIRE(planner.update(g.centre(10, 10)));
    INFO(name_of(algorithm));
    CHECK(planner.path_cost() == Approx(0.1 * octile(30, 10)).epsilon(kSum));
    CHECK(planner.path().size() == 31);  // 30 steps, either kind
    CHECK(planner.path().front() == g.cell(10, 10));
    CHECK(planner.path().back() == g.cell(40, 20));
    // The sub-goal: 1 m along the path from the robot, in sight.
    CHECK(distance(planner.subgoal(), g.centre(10, 10)) <= 1.0 + 1e-9);
    CHECK(distance(planner.subgoal(), g.centre(10, 10)) >= 0.9);
  }
}

TEST_CASE("planner: round a wall's end the path costs the two octile legs through the corner", "[planner]") {
  // A wall of occupied cells in column 25, rows 0-40, no inflation: every path crosses column 25
  // at row 41 or above, so the best one costs octile(start, (25, 41)) + octile((25, 41), goal).
  for (const auto algorithm : {PlannerAlgorithm::DStarLite, PlannerAlgorithm::AStar}) {
    Grid g(50, 60);
    g.wall(25, 0, 40);
    const Point target = g.centre(40, 20);
    g.grid->set_goal_region(target, 0.01);
    g.grid->commit();
    Planner planner(*g.grid, planner_spec(algorithm), target);
    REQUIRE(planner.update(g.centre(10, 20)));
    INFO(name_of(algorithm));
    CHECK(planner.path_cost() == Approx(0.1 * (octile(15, 21) + octile(15, 21))).epsilon(kSum));
    for (std::int32_t c : planner.path()) CHECK_FALSE(g.grid->occupied(c));
    // The sub-goal is pulled back along the path until the robot sees it: never behind the wall.
    CHECK(planner.subgoal().x <= 2.5);
  }
}

TEST_CASE("planner: the inflation keeps the path its radius from the wall", "[planner]") {
  Grid g(50, 60, 0.3);  // blocked within 0.3 m (3 cells) of an occupied cell
  g.wall(25, 0, 40);
  const Point target = g.centre(40, 20);
  g.grid->set_goal_region(target, 0.01);
  g.grid->commit();
  Planner planner(*g.grid, planner_spec(PlannerAlgorithm::DStarLite), target);
  REQUIRE(planner.update(g.centre(10, 20)));
  // Blocked: the cells closer than 3 cells (centre to centre) to a wall cell. Every path then
  // crosses column 25 at row 43 or above: the two octile legs through (25, 43) are a lower
  // bound, which the rounded corner of the inflation makes the path exceed a little.
  for (std::int32_t c : planner.path()) CHECK(g.grid->clearance(c) >= 0.3 - 1e-9);
  const double bound = 0.1 * (octile(15, 23) + octile(15, 23));
  CHECK(planner.path_cost() >= bound - 1e-9);
  // Round the inflated end (a disc of 3 cells) an 8-connected path gives away less than 3 cells.
  CHECK(planner.path_cost() <= bound + 0.1 * 3.0);
  Planner astar(*g.grid, planner_spec(PlannerAlgorithm::AStar), target);
  REQUIRE(astar.update(g.centre(10, 20)));
  CHECK(planner.path_cost() == Approx(astar.path_cost()).epsilon(kExact));
}

TEST_CASE("planner: D* Lite repaired after map changes equals a fresh A*", "[planner]") {
  std::mt19937 random(11);
  Grid g(60, 45, 0.2);
  const Point target = g.centre(52, 38);
  g.grid->set_goal_region(target, 0.15);
  g.grid->commit();
  Planner dstar(*g.grid, planner_spec(PlannerAlgorithm::DStarLite), target);
  Point robot = g.centre(4, 4);
  REQUIRE(dstar.update(robot));
  int compared = 0, without_path = 0;
  for (int round = 0; round < 40; ++round) {
    // Walls appear (and a few vanish) anywhere, also on the current path.
    for (int k = 0; k < 4; ++k) {
      const int i = 1 + static_cast<int>(random() % 58), j = 1 + static_cast<int>(random() % 43);
      const bool vertical = random() % 2 == 0;
      const bool add = round < 12 || random() % 2 != 0;
      for (int n = 0; n < 6; ++n) {
        const int ci = vertical ? i : std::min(59, i + n), cj = vertical ? std::min(44, j + n) : j;
        const std::int32_t c = g.cell(ci, cj);
        if (distance(g.grid->centre(c), target) < 0.5 || distance(g.grid->centre(c), robot) < 0.5) continue;
        g.grid->set_occupied(c, add);
      }
    }
    // Rounds 20-24: a ring seals the target (no path), then opens again.
    if (round == 20 || round == 25)
      for (int k = 45; k <= 59; ++k)
        for (const std::int32_t c : {g.cell(k, 31), g.cell(45, std::min(44, k - 14))})
          g.grid->set_occupied(c, round == 20);
    g.grid->commit();
    const bool found = dstar.update(robot);
    CHECK(dstar.broken_invariants() == 0);
    Planner fresh(*g.grid, planner_spec(PlannerAlgorithm::AStar), target);
    const bool fresh_found = fresh.update(robot);
    INFO("round " << round);
    REQUIRE(found == fresh_found);
    if (found) {
      // The path D* Lite follows costs what it says, on the map as it is now.
      double walked = 0.0;
      const auto p = dstar.path();
      for (std::size_t i = 1; i < p.size(); ++i) {
        const int di = std::abs(p[i] % 60 - p[i - 1] % 60), dj = std::abs(p[i] / 60 - p[i - 1] / 60);
        walked += (di + dj == 2 ? kSqrt2 : 1.0) * g.grid->cost(p[i]);
      }
      CHECK(0.1 * walked == Approx(dstar.path_cost()).epsilon(kSum));
      CHECK(dstar.path_cost() == Approx(fresh.path_cost()).epsilon(kExact));
      ++compared;
      // The robot moves a cell along its path (D* Lite's moving start).
      const auto path = dstar.path();
      robot = g.grid->centre(path[std::min<std::size_t>(1, path.size() - 1)]);
    } else {
      ++without_path;
    }
  }
  INFO(compared << " rounds with a path, " << without_path << " without");
  CHECK(compared >= 20);  // the test compares plans, not only "no path"
  CHECK(without_path >= 3);
  CHECK(dstar.replans() >= 5);
}

TEST_CASE("planner: a target sealed by a ring of walls has no path", "[planner]") {
  Grid g(40, 40);
  for (int k = 20; k <= 30; ++k) {  // a square ring round (25, 25)
    g.grid->set_occupied(g.cell(k, 20), true);
    g.grid->set_occupied(g.cell(k, 30), true);
    g.grid->set_occupied(g.cell(20, k), true);
    g.grid->set_occupied(g.cell(30, k), true);
  }
  const Point target = g.centre(25, 25);
  g.grid->set_goal_region(target, 0.2);
  g.grid->commit();
  for (const auto algorithm : {PlannerAlgorithm::DStarLite, PlannerAlgorithm::AStar}) {
    Planner planner(*g.grid, planner_spec(algorithm), target);
    CHECK_FALSE(planner.update(g.centre(5, 5)));
    CHECK_FALSE(planner.has_path());
    CHECK(std::isinf(planner.path_cost()));
    // One gap in the ring, and there is one again.
    g.grid->set_occupied(g.cell(25, 20), false);
    g.grid->commit();
    CHECK(planner.update(g.centre(5, 5)));
    g.grid->set_occupied(g.cell(25, 20), true);
    g.grid->commit();
  }
}

TEST_CASE("planner: a robot standing in a blocked cell plans from the nearest open one", "[planner]") {
  Grid g(40, 40, 0.3);
  g.wall(20, 0, 39);  // the robot is 0.1 m from a wall: inside the inflation
  const Point target = g.centre(5, 30);
  g.grid->set_goal_region(target, 0.01);
  g.grid->commit();
  Planner planner(*g.grid, planner_spec(PlannerAlgorithm::DStarLite), target);
  REQUIRE(planner.update(g.centre(19, 5)));
  // Blocked: closer than 0.3 m to the wall (columns 18, 19); column 17 is the first open one.
  CHECK(planner.path().front() == g.cell(17, 5));
  CHECK(planner.path_cost() == Approx(0.1 * octile(12, 25)).epsilon(kSum));
}
