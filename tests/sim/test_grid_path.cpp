// SPDX-License-Identifier: GPL-3.0-or-later
// The grid planner behind the generators' solvability check and optimal path length, against
// path lengths computed by hand.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "sim/grid_path.hpp"

using namespace fuzzynav::sim;

namespace {
Wall box(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, true};
}
}  // namespace

TEST_CASE("grid: the clearance of a cell is the distance from its centre to the nearest outline", "[grid]") {
  const std::vector<Wall> walls{box(0, 0, 4, 2)};
  const std::vector<Obstacle> obstacles{CircleObstacle{{2.0, 1.0}, 0.25}};
  const ClearanceGrid grid(walls, obstacles, {{0, 0}, {4, 2}}, 0.1, 1.0);
  CHECK(grid.width() == 40);
  CHECK(grid.height() == 20);
  // Cell (5, 5) has its centre at (0.55, 0.55): 0.55 m from the south and west walls, and
  // |(0.55, 0.55) - (2, 1)| - 0.25 = 1.268 m from the post (beyond the 1 m cap).
  CHECK(grid.at(5, 5) == Approx(0.55).margin(1e-6));  // float storage: 1e-6 m
  // (1.55, 1.05): |(-0.45, 0.05)| - 0.25 = 0.203 m from the post's surface, nearer than any wall.
  CHECK(grid.at(15, 10) == Approx(std::hypot(0.45, 0.05) - 0.25).margin(1e-6));
  // Inside the post: solid.
  CHECK(grid.at(20, 10) == 0.0);
  // Far from everything the value is capped.
  const ClearanceGrid open({}, {}, {{0, 0}, {10, 10}}, 0.5, 0.7);
  CHECK(open.at(10, 10) == Approx(0.7).margin(1e-6));
}

TEST_CASE("grid: a straight corridor's shortest path is the straight line", "[grid]") {
  const std::vector<Wall> walls{box(0, 0, 10, 2)};
  const ClearanceGrid grid(walls, {}, {{0, 0}, {10, 2}}, 0.05, 1.0);
  const auto path = grid_shortest_path(grid, {1.0, 1.0}, {9.0, 1.0}, 0.35);
  REQUIRE(path);
  // The string pulling leaves the straight line between the two ends.
  CHECK(path->length == Approx(8.0).margin(1e-9));
  CHECK(path->points.size() == 2);
  CHECK(grid_reachable(grid, {1.0, 1.0}, {9.0, 1.0}, 0.9));
  // No cell of a 2 m corridor has more than 1 m clearance.
  CHECK_FALSE(grid_reachable(grid, {1.0, 1.0}, {9.0, 1.0}, 1.01));
  CHECK_FALSE(grid_shortest_path(grid, {1.0, 1.0}, {9.0, 1.0}, 1.01));
}

TEST_CASE("grid: around the end of a wall the path wraps a disc of the clearance radius", "[grid]") {
  // Start and target on either side of a wall from (0, -5) to (0, h); the shortest path of a
  // disc of radius r goes round the wall's end P = (0, h): two tangents of length
  // sqrt(D^2 - r^2) (D = |A - P|) and an arc of r (2 pi - gamma - 2 acos(r / D)), gamma the angle
  // APB.
  const double d = 3.0, h = 1.0, r = 0.35;
  const std::vector<Wall> walls{Wall{{{0.0, -5.0}, {0.0, h}}, false}};
  const ClearanceGrid grid(walls, {}, {{-6, -6}, {6, 6}}, 0.02, 1.0);
  const auto path = grid_shortest_path(grid, {-d, 0.0}, {d, 0.0}, r);
  REQUIRE(path);
  const double D = std::hypot(d, h);
  const double gamma = 2.0 * std::atan(d / h);
  const double expected =
      2.0 * std::sqrt(D * D - r * r) + r * (2.0 * std::numbers::pi - gamma - 2.0 * std::acos(r / D));
  // A path through cell centres that all keep r from the wall end lies outside the disc, so it is
  // a little longer than the geodesic; the arc's polygon and the grid cost about two cells.
  CHECK(path->length >= expected - 0.02);
  CHECK(path->length == Approx(expected).margin(0.04));
  // It is far shorter than going round the wall's far end.
  CHECK(path->length < 2.0 * std::hypot(d, 5.0));
}

TEST_CASE("grid: a target walled off is unreachable, a start inside an obstacle has no path", "[grid]") {
  const std::vector<Wall> walls{box(0, 0, 10, 4), Wall{{{5.0, 0.0}, {5.0, 4.0}}, false}};
  const ClearanceGrid grid(walls, {}, {{0, 0}, {10, 4}}, 0.05, 1.0);
  CHECK_FALSE(grid_reachable(grid, {2.0, 2.0}, {8.0, 2.0}, 0.1));
  CHECK_FALSE(grid_shortest_path(grid, {2.0, 2.0}, {8.0, 2.0}, 0.1));
  const std::vector<Obstacle> rock{RectangleObstacle{{2.0, 2.0}, {1.0, 1.0}, 0.3}};
  const ClearanceGrid blocked({box(0, 0, 10, 4)}, rock, {{0, 0}, {10, 4}}, 0.05, 1.0);
  CHECK_FALSE(grid_shortest_path(blocked, {2.0, 2.0}, {8.0, 2.0}, 0.1));
  CHECK(blocked.clearance_at({2.0, 2.0}) == 0.0);
  // Outside the grid counts as blocked.
  CHECK_FALSE(grid_reachable(grid, {-1.0, 2.0}, {2.0, 2.0}, 0.1));
}
