// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/sensors.hpp"

using namespace fuzzynav::sim;
using Catch::Detail::Approx;

namespace {
// Hand-computed distances from short decimal geometry: 1e-9 m absorbs the rounding.
constexpr double kTight = 1e-9;
const Footprint kFootprint{0.3, 0.2, 0.2};
const double kDegree = std::numbers::pi / 180.0;

SensorSetup setup_30_degrees() {
  SensorSetup setup;
  setup.cone_width = 30 * kDegree;
  setup.rays_per_sector = 7;  // -15, -10, ..., +15 degrees around each sector's centre
  setup.range = 2.0;
  setup.nothing_seen = 3.0;
  return setup;
}
Wall wall(std::vector<Vec2> points) { return Wall{std::move(points), false}; }
}  // namespace

TEST_CASE("ray angles spread over the cone, edges included", "[sensors]") {
  const auto angles = sector_ray_angles(1.0, 0.4, 5);
  REQUIRE(angles.size() == 5);
  CHECK(angles.front() == Approx(0.8).margin(kTight));
  CHECK(angles[2] == Approx(1.0).margin(kTight));
  CHECK(angles.back() == Approx(1.2).margin(kTight));
  CHECK(sector_ray_angles(0.5, 0.4, 1) == std::vector<double>{0.5});
}

TEST_CASE("sector readings are distances from the footprint's edge", "[sensors]") {
  // Front wall 1.5 m ahead of the reference point, left wall 1 m to the left, back wall 1 m
  // behind, nothing on the right.
  const World world({wall({{1.5, -5}, {1.5, 5}}), wall({{-5, 1}, {1.4, 1}}), wall({{-1, -5}, {-1, 0.9}})},
                    {});
  RangeSensors sensors(world, setup_30_degrees(), kFootprint);
  const RangeReadings r = sensors.read({0, 0, 0});
  // The centre ray is the shortest: an off-centre ray at angle a meets the wall at 1.5 / cos a
  // and leaves the footprint at 0.3 / cos a, so its reading 1.2 / cos a is longer.
  CHECK(r.front() == Approx(1.5 - 0.3).margin(kTight));
  CHECK(r[Sector::Front].seen);
  CHECK(r[Sector::Front].hit.x == Approx(1.5).margin(kTight));
  CHECK(r.left() == Approx(1.0 - 0.2).margin(kTight));
  CHECK(r.back() == Approx(1.0 - 0.2).margin(kTight));
  CHECK_FALSE(r[Sector::Right].seen);
  CHECK(r.right() == 3.0);  // nothing seen = the navigator's range maximum

  SECTION("the sectors turn with the robot") {
    // Heading +90 degrees: the front looks along +y (the wall at y = 1 is 1 - 0.3 away) and the
    // right sector along +x (the wall at x = 1.5 is 1.5 - 0.2 away).
    const RangeReadings turned = sensors.read({0, 0, std::numbers::pi / 2});
    CHECK(turned.front() == Approx(0.7).margin(kTight));
    CHECK(turned.right() == Approx(1.3).margin(kTight));
    CHECK(turned.left() == Approx(1.0 - 0.2).margin(kTight));  // the wall at x = -1
  }
}

TEST_CASE("a sector sees only within its cone, edge rays included", "[sensors]") {
  // A short wall at x = 1 that only the +15 degree ray meets (at y = tan 15 = 0.268; the
  // +10 degree ray passes at y = 0.176).
  SECTION("inside the edge") {
    const World world({wall({{1, 0.22}, {1, 0.30}})}, {});
    RangeSensors sensors(world, setup_30_degrees(), kFootprint);
    const RangeReadings r = sensors.read({0, 0, 0});
    REQUIRE(r[Sector::Front].seen);
    // Along the 15 degree ray the wall is 1 / cos 15 away and the footprint's front edge 0.3 / cos 15.
    CHECK(r.front() == Approx(0.7 / std::cos(15 * kDegree)).margin(kTight));
  }
  SECTION("just outside the cone") {
    const World world({wall({{1, 0.28}, {1, 0.40}})}, {});
    RangeSensors sensors(world, setup_30_degrees(), kFootprint);
    CHECK_FALSE(sensors.read({0, 0, 0})[Sector::Front].seen);
  }
  SECTION("a single ray sees only straight ahead") {
    SensorSetup one = setup_30_degrees();
    one.rays_per_sector = 1;
    const World world({wall({{1, 0.22}, {1, 0.30}})}, {});
    RangeSensors sensors(world, one, kFootprint);
    CHECK_FALSE(sensors.read({0, 0, 0})[Sector::Front].seen);
  }
}

TEST_CASE("nothing within range reads as nothing seen", "[sensors]") {
  // The front wall is 2.31 m from the front edge: beyond the 2 m range.
  const World world({wall({{2.61, -5}, {2.61, 5}})}, {});
  RangeSensors sensors(world, setup_30_degrees(), kFootprint);
  RangeReadings r = sensors.read({0, 0, 0});
  CHECK_FALSE(r[Sector::Front].seen);
  CHECK(r.front() == 3.0);
  // Moved 0.32 m closer, it is 1.99 m away: seen.
  r = sensors.read({0.32, 0, 0});
  CHECK(r[Sector::Front].seen);
  CHECK(r.front() == Approx(1.99).margin(kTight));
}

TEST_CASE("an obstacle inside the footprint reads 0", "[sensors]") {
  const World world({}, {CircleObstacle{{0.25, 0}, 0.02}});
  RangeSensors sensors(world, setup_30_degrees(), kFootprint);
  CHECK(sensors.read({0, 0, 0}).front() == 0.0);
}

TEST_CASE("sensor noise is seeded, centred and clamped", "[sensors][noise]") {
  SensorSetup noisy = setup_30_degrees();
  noisy.noise_sigma = 0.05;
  const World world({wall({{1.5, -5}, {1.5, 5}}), wall({{-5, 0.25}, {0.3, 0.25}})}, {});
  RangeSensors sensors(world, noisy, kFootprint);
  Random a(7), b(7), c(8);
  bool differs = false;
  for (int i = 0; i < 20; ++i) {
    const RangeReadings ra = sensors.read({0, 0, 0}, &a), rb = sensors.read({0, 0, 0}, &b);
    const RangeReadings rc = sensors.read({0, 0, 0}, &c);
    CHECK(ra.front() == rb.front());  // same seed, same readings
    differs = differs || ra.front() != rc.front();
    CHECK(ra.right() == 3.0);  // nothing seen stays exact
  }
  CHECK(differs);
  // Mean of n noisy readings: within 5 standard errors (5 * 0.05 / sqrt(n)) of the true 1.2 m.
  const int n = 4000;
  double sum = 0.0, left_min = 1.0;
  Random random(11);
  for (int i = 0; i < n; ++i) {
    const RangeReadings r = sensors.read({0, 0, 0}, &random);
    sum += r.front();
    left_min = std::min(left_min, r.left());
  }
  CHECK(std::abs(sum / n - 1.2) < 5 * 0.05 / std::sqrt(double(n)));
  // The left wall is 5 cm from the side: one sigma; readings below 0 are clamped to 0.
  CHECK(left_min == 0.0);
}
