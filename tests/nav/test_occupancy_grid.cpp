// SPDX-License-Identifier: GPL-3.0-or-later
// The online map (nav/occupancy_grid.hpp): what one ray does to the log-odds of the cells it
// crosses, inflation and the clearance cost from the distance transform, the goal disc.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "nav/occupancy_grid.hpp"
#include "nav/state.hpp"

using namespace fuzzynav::nav;
using Catch::Detail::Approx;

namespace {
MapSpec spec_at(double resolution) {
  MapSpec s;
  s.enabled = true;
  s.resolution = resolution;
  return s;
}
}  // namespace

TEST_CASE("a ray lowers the log-odds of the cells it crosses and raises its hit cell", "[map]") {
  const MapSpec spec = spec_at(0.1);
  OccupancyGrid grid(spec, {0.0, 0.0}, {5.0, 3.0}, 0.25, 0.0);
  REQUIRE(grid.width() == 50);
  REQUIRE(grid.height() == 30);
  // From the middle of cell (5, 10) along +x; the surface 1.97 m ahead, at x = 2.52: the hit is
  // placed half a cell beyond it (x = 2.57, cell 25).
  grid.integrate_ray({0.55, 1.05}, 0.0, 1.97, true, 0.0);
  grid.commit();
  const int row = 10;
  for (int i = 5; i <= 24; ++i) {
    const std::int32_t cell = row * 50 + i;
    INFO("cell " << i);
    CHECK(grid.known(cell));
    CHECK(grid.log_odds(cell) == Approx(spec.miss));
    CHECK_FALSE(grid.occupied(cell));
  }
  const std::int32_t hit = row * 50 + 25;
  CHECK(grid.log_odds(hit) == Approx(spec.hit));
  CHECK(grid.occupied(hit));
  CHECK_FALSE(grid.known(row * 50 + 26));  // beyond the hit: not seen
  CHECK_FALSE(grid.known((row + 1) * 50 + 10));
  CHECK(grid.known_cells() == 21);
  CHECK(grid.occupied_cells() == 1);

  // Inflation and clearance cost around the occupied cell (centres 0.1 m apart).
  CHECK(grid.blocked(hit));
  CHECK(grid.blocked(row * 50 + 23));        // 0.2 m < 0.25
  CHECK_FALSE(grid.blocked(row * 50 + 22));  // 0.3 m
  CHECK(grid.clearance(row * 50 + 22) == Approx(0.3));

  // The same ray again in the same batch counts once; in the next batch again.
  std::vector<RayReading> rays{{0.0, 1.97, true}, {0.0, 1.97, true}};
  grid.integrate({0.55, 1.05, 0.0}, rays, 0.0);
  grid.commit();
  CHECK(grid.log_odds(row * 50 + 10) == Approx(2 * spec.miss));
  CHECK(grid.log_odds(hit) == Approx(2 * spec.hit));

  // Rays that hit nothing clear the cell they saw occupied, down to the minimum log-odds.
  for (int k = 0; k < 10; ++k) {
    std::vector<RayReading> clear{{0.0, 3.0, false}};
    grid.integrate({0.55, 1.05, 0.0}, clear, 0.0);
    grid.commit();
  }
  CHECK_FALSE(grid.occupied(hit));
  CHECK(grid.log_odds(hit) == Approx(spec.min_log_odds));
  CHECK_FALSE(grid.blocked(row * 50 + 23));
  CHECK(grid.occupied_cells() == 0);
}

TEST_CASE("a ray's cells follow its direction, whatever the quadrant", "[map]") {
  OccupancyGrid grid(spec_at(0.1), {-2.0, -2.0}, {2.0, 2.0}, 0.2, 0.0);
  for (double angle : {0.3, 2.0, -2.5, -0.9}) {
    grid.integrate_ray({0.05, 0.05}, angle, 1.0, true, 0.0);
    grid.commit();
    const Point end{0.05 + 1.05 * std::cos(angle), 0.05 + 1.05 * std::sin(angle)};
    INFO("angle " << angle);
    CHECK(grid.occupied(grid.cell_of(end)));
    const Point middle{0.05 + 0.5 * std::cos(angle), 0.05 + 0.5 * std::sin(angle)};
    CHECK(grid.known(grid.cell_of(middle)));
    CHECK_FALSE(grid.occupied(grid.cell_of(middle)));
  }
}

TEST_CASE("the clearance cost decays over the band beyond the inflation, and the goal disc is never inflated",
          "[map]") {
  MapSpec spec = spec_at(0.1);
  spec.clearance = 0.5;
  OccupancyGrid grid(spec, {0.0, 0.0}, {4.0, 2.0}, 0.3, 4.0);
  grid.set_goal_region({1.55, 1.05}, 0.35);  // cells 12-18 of row 10
  grid.set_occupied(10 * 40 + 20, true);     // centre (2.05, 1.05)
  grid.commit();
  auto cost_at = [&](int i) { return grid.cost(10 * 40 + i); };
  CHECK(cost_at(20) == kBlocked);
  CHECK(cost_at(19) == kBlocked);  // 0.1 m from it
  CHECK(cost_at(21) == kBlocked);
  CHECK(cost_at(18) == Approx(1.0 + 4.0).epsilon(1e-6));  // 0.2 m, but in the goal disc: not blocked
  CHECK(cost_at(17) == Approx(1.0 + 4.0 * std::pow((0.8 - 0.3) / 0.5, 2)).epsilon(1e-5));
  CHECK(cost_at(24) == Approx(1.0 + 4.0 * std::pow((0.8 - 0.4) / 0.5, 2)).epsilon(1e-5));
  CHECK(cost_at(27) == Approx(1.0 + 4.0 * std::pow((0.8 - 0.7) / 0.5, 2)).epsilon(1e-5));
  CHECK(cost_at(29) == 1.0f);  // 0.9 m: beyond the band
  CHECK(grid.in_goal(10 * 40 + 15));
  CHECK(grid.in_goal(10 * 40 + 18));
  CHECK_FALSE(grid.in_goal(10 * 40 + 19));
}

TEST_CASE("a map beyond the cell limit is refused with a way out", "[map]") {
  const MapSpec spec = spec_at(0.01);
  try {
    OccupancyGrid grid(spec, {0.0, 0.0}, {100.0, 100.0}, 0.3, 0.0);
    FAIL("no error");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("coarser resolution") != std::string::npos);
  }
}
