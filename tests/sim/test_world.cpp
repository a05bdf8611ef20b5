// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/world.hpp"

using namespace fuzzynav::sim;
using Catch::Detail::Approx;

namespace {
// Geometry below is built from short decimal numbers; 1e-9 m absorbs the rounding of the
// intersection formulas (a few ulps of values of order 1-10).
constexpr double kTight = 1e-9;

Wall wall(std::vector<Vec2> points) { return Wall{std::move(points), false}; }

// A footprint with different front and rear extents, so that mixing them up shows.
const Footprint kFootprint{0.3, 0.2, 0.2};
}  // namespace

TEST_CASE("rays hit walls at hand-computed points", "[world][ray]") {
  const World world({wall({{2, -5}, {2, 5}})}, {});
  SECTION("head on") {
    const auto hit = world.cast_ray({0, 0}, {1, 0}, 10);
    REQUIRE(hit);
    CHECK(hit->distance == Approx(2.0).margin(kTight));
    CHECK(hit->point.x == Approx(2.0).margin(kTight));
    CHECK(hit->point.y == Approx(0.0).margin(kTight));
    CHECK(hit->normal.x == Approx(-1.0).margin(kTight));
    CHECK(hit->normal.y == Approx(0.0).margin(kTight));
    CHECK(hit->body == 0u);
  }
  SECTION("at 45 degrees") {
    const double c = std::sqrt(0.5);
    const auto hit = world.cast_ray({0, 0}, {c, c}, 10);
    REQUIRE(hit);
    CHECK(hit->distance == Approx(2.0 * std::sqrt(2.0)).margin(kTight));
    CHECK(hit->point.y == Approx(2.0).margin(kTight));
  }
  SECTION("the normal faces the ray from either side") {
    const auto hit = world.cast_ray({4, 1}, {-1, 0}, 10);
    REQUIRE(hit);
    CHECK(hit->distance == Approx(2.0).margin(kTight));
    CHECK(hit->normal.x == Approx(1.0).margin(kTight));
  }
  SECTION("out of reach, pointing away, parallel, past the end") {
    CHECK_FALSE(world.cast_ray({0, 0}, {1, 0}, 1.99));
    CHECK_FALSE(world.cast_ray({0, 0}, {-1, 0}, 10));
    CHECK_FALSE(world.cast_ray({0, 0}, {0, 1}, 10));
    CHECK_FALSE(world.cast_ray({0, 0}, unit_vector(std::atan2(5.01, 2.0)), 10));
    CHECK(world.cast_ray({0, 0}, unit_vector(std::atan2(4.99, 2.0)), 10));
  }
  SECTION("reach exactly to the wall counts") { CHECK(world.cast_ray({0, 0}, {1, 0}, 2.0)); }
}

TEST_CASE("the nearest of several hits is reported", "[world][ray]") {
  const World world({wall({{3, -5}, {3, 5}}), wall({{2, -5}, {2, 5}}), wall({{-1, -5}, {-1, 5}})}, {});
  const auto hit = world.cast_ray({0, 0}, {1, 0}, 10);
  REQUIRE(hit);
  CHECK(hit->distance == Approx(2.0).margin(kTight));
  CHECK(hit->body == 1u);
}

TEST_CASE("rays hit circles, rotated rectangles and polygons", "[world][ray]") {
  SECTION("circle") {
    const World world({}, {CircleObstacle{{5, 0}, 1.0}});
    auto hit = world.cast_ray({0, 0}, {1, 0}, 10);
    REQUIRE(hit);
    CHECK(hit->distance == Approx(4.0).margin(kTight));
    CHECK(hit->normal.x == Approx(-1.0).margin(kTight));
    hit = world.cast_ray({0, 0.5}, {1, 0}, 10);
    REQUIRE(hit);
    CHECK(hit->distance == Approx(5.0 - std::sqrt(1.0 - 0.25)).margin(kTight));
    CHECK(hit->normal.y == Approx(0.5).margin(kTight));  // (point - centre) / r = (-0.866, 0.5)
    hit = world.cast_ray({0, 1.0}, {1, 0}, 10);          // tangent
    REQUIRE(hit);
    // Tangent: the hit is where the quadratic's discriminant is 0, and the distance is
    // b - sqrt(disc). Rounding leaves disc off by a few eps * |origin - centre|^2 (26 here, so
    // ~1e-14), and the square root turns that into an error of about sqrt(1e-14) = 1e-7 in the
    // distance: 1e-6 is that bound with a factor of 10, where kTight (1e-9) could fail.
    CHECK(hit->distance == Approx(5.0).margin(1e-6));
    CHECK_FALSE(world.cast_ray({0, 1.01}, {1, 0}, 10));
  }
  SECTION("a rectangle turned 45 degrees (a diamond with corners at x = 4, 6 and y = +-1)") {
    const World world({},
                      {RectangleObstacle{{5, 0}, {std::sqrt(2.0), std::sqrt(2.0)}, std::numbers::pi / 4}});
    auto hit = world.cast_ray({0, 0}, {1, 0}, 10);
    REQUIRE(hit);
    CHECK(hit->distance == Approx(4.0).margin(kTight));
    hit = world.cast_ray({0, 0.5}, {1, 0}, 10);  // meets the edge x - y = 4 at x = 4.5
    REQUIRE(hit);
    CHECK(hit->distance == Approx(4.5).margin(kTight));
    CHECK(hit->normal.x == Approx(-std::sqrt(0.5)).margin(kTight));
    CHECK(hit->normal.y == Approx(std::sqrt(0.5)).margin(kTight));
  }
  SECTION("polygon") {
    const World world({}, {PolygonObstacle{{{3, -1}, {4, 0}, {3, 1}}}});
    const auto hit = world.cast_ray({0, 0.5}, {1, 0}, 10);
    REQUIRE(hit);
    CHECK(hit->distance == Approx(3.0).margin(kTight));
    CHECK(world.body_count() == 1u);
  }
}

TEST_CASE("the footprint touching nothing has no contacts", "[world][contact]") {
  const World world({wall({{0.3, -1}, {0.3, 1}}), wall({{-1, 0.25}, {1, 0.25}})},
                    {CircleObstacle{{-0.5, 0}, 0.3}});
  std::vector<Contact> contacts;
  world.contacts({0, 0, 0}, kFootprint, contacts);
  CHECK(contacts.empty());  // the front edge lies exactly on the first wall: touching is no overlap
}

TEST_CASE("the front edge pressed into a wall gives two corner contacts", "[world][contact]") {
  const World world({wall({{0.29, -1}, {0.29, 1}})}, {});
  std::vector<Contact> contacts;
  world.contacts({0, 0, 0}, kFootprint, contacts);
  REQUIRE(contacts.size() == 2);
  for (const Contact& c : contacts) {
    CHECK(c.depth == Approx(0.01).margin(kTight));
    CHECK(c.normal.x == Approx(-1.0).margin(kTight));
    CHECK(c.normal.y == Approx(0.0).margin(kTight));
    CHECK(c.point.x == Approx(0.3).margin(kTight));
    CHECK(std::abs(c.point.y) == Approx(0.2).margin(kTight));
  }
  // The footprint moved by depth * normal no longer overlaps.
  world.contacts({-0.01 - 1e-9, 0, 0}, kFootprint, contacts);
  CHECK(contacts.empty());
}

TEST_CASE("a turned footprint touches a wall with its lowest corner", "[world][contact]") {
  // Heading 30 degrees: the rear-right corner (-0.2, -0.2) sits at
  // (-0.2 cos30 + 0.2 sin30, -0.2 sin30 - 0.2 cos30) = (-0.0732, -0.2732).
  const double angle = std::numbers::pi / 6;
  const Vec2 corner = rotate({-0.2, -0.2}, angle);
  const World world({wall({{-2, -0.25}, {2, -0.25}})}, {});
  std::vector<Contact> contacts;
  world.contacts({0, 0, angle}, kFootprint, contacts);
  REQUIRE(contacts.size() == 1);
  CHECK(contacts[0].depth == Approx(-0.25 - corner.y).margin(kTight));
  CHECK(contacts[0].point.x == Approx(corner.x).margin(kTight));
  CHECK(contacts[0].normal.y == Approx(1.0).margin(kTight));
}

TEST_CASE("an obstacle's corner poking into the robot's side pushes along the side's normal",
          "[world][contact]") {
  // A square turned 45 degrees with its lowest corner at (0.05, 0.19): 1 cm into the left side (y = 0.2).
  const double half_diagonal = std::sqrt(0.5);
  const World world({}, {RectangleObstacle{{0.05, 0.19 + half_diagonal}, {1, 1}, std::numbers::pi / 4}});
  std::vector<Contact> contacts;
  world.contacts({0, 0, 0}, kFootprint, contacts);
  REQUIRE(contacts.size() == 1);  // both edges meeting at the corner report it: merged into one
  CHECK(contacts[0].depth == Approx(0.01).margin(kTight));
  CHECK(contacts[0].normal.x == Approx(0.0).margin(kTight));
  CHECK(contacts[0].normal.y == Approx(-1.0).margin(kTight));
  CHECK(contacts[0].point.x == Approx(0.05).margin(kTight));
  CHECK(contacts[0].point.y == Approx(0.19).margin(kTight));
}

TEST_CASE("a wall split into straight pieces gives no sideways ghost contacts", "[world][contact]") {
  // The right side (y = -0.2) is 1 cm into a wall at y = -0.19 whose pieces join at x = 0.295,
  // 5 mm behind the front edge. The piece beyond the joint overlaps the footprint by only 5 mm
  // along x: taken alone it would push the robot backwards; the joint is straight, so it must not.
  const World world({wall({{-5, -0.19}, {0.295, -0.19}, {5, -0.19}})}, {});
  std::vector<Contact> contacts;
  world.contacts({0, 0, 0}, kFootprint, contacts);
  REQUIRE_FALSE(contacts.empty());
  for (const Contact& c : contacts) {
    CHECK(c.normal.x == Approx(0.0).margin(kTight));
    CHECK(c.normal.y == Approx(1.0).margin(kTight));
    CHECK(c.depth == Approx(0.01).margin(kTight));
  }
  SECTION("but a wall that starts there does push it back") {
    const World free_end({wall({{0.295, -0.19}, {5, -0.19}})}, {});
    free_end.contacts({0, 0, 0}, kFootprint, contacts);
    REQUIRE(contacts.size() == 1);
    CHECK(contacts[0].normal.x == Approx(-1.0).margin(kTight));
    CHECK(contacts[0].depth == Approx(0.005).margin(kTight));
    CHECK(contacts[0].point.x == Approx(0.295).margin(kTight));
    CHECK(contacts[0].point.y == Approx(-0.19).margin(kTight));
  }
}

TEST_CASE("contacts with circles", "[world][contact]") {
  std::vector<Contact> contacts;
  SECTION("ahead") {
    World({}, {CircleObstacle{{0.5, 0}, 0.25}}).contacts({0, 0, 0}, kFootprint, contacts);
    REQUIRE(contacts.size() == 1);
    CHECK(contacts[0].depth == Approx(0.05).margin(kTight));
    CHECK(contacts[0].normal.x == Approx(-1.0).margin(kTight));
    CHECK(contacts[0].point.x == Approx(0.3).margin(kTight));
  }
  SECTION("at a corner") {
    World({}, {CircleObstacle{{0.4, 0.3}, 0.15}}).contacts({0, 0, 0}, kFootprint, contacts);
    REQUIRE(contacts.size() == 1);
    CHECK(contacts[0].depth == Approx(0.15 - std::sqrt(0.02)).margin(kTight));
    CHECK(contacts[0].normal.x == Approx(-std::sqrt(0.5)).margin(kTight));
    CHECK(contacts[0].normal.y == Approx(-std::sqrt(0.5)).margin(kTight));
  }
  SECTION("centre inside the footprint: out through the nearest face") {
    // The footprint spans x in [-0.2, 0.3]; the centre at x = 0.25 is 0.05 from the front.
    World({}, {CircleObstacle{{0.25, 0}, 0.1}}).contacts({0, 0, 0}, kFootprint, contacts);
    REQUIRE(contacts.size() == 1);
    CHECK(contacts[0].depth == Approx(0.15).margin(kTight));
    CHECK(contacts[0].normal.x == Approx(-1.0).margin(kTight));
  }
  SECTION("just apart") {
    World({}, {CircleObstacle{{0.55 + 1e-6, 0}, 0.25}}).contacts({0, 0, 0}, kFootprint, contacts);
    CHECK(contacts.empty());
  }
}

TEST_CASE("a robot moving into a wall corner registers both walls", "[world][contact]") {
  // Inner corner at (0.29, 0.19): the front-left corner (0.3, 0.2) is 1 cm into each wall.
  const World world({wall({{-2, 0.19}, {0.29, 0.19}, {0.29, -2}})}, {});
  std::vector<Contact> contacts;
  world.contacts({0, 0, 0}, kFootprint, contacts);
  bool pushed_back = false, pushed_right = false;
  for (const Contact& c : contacts) {
    CHECK(c.depth > 0.0);
    CHECK(c.depth <= 0.01 + kTight);
    pushed_back = pushed_back || c.normal.x == Approx(-1.0).margin(kTight);
    pushed_right = pushed_right || c.normal.y == Approx(-1.0).margin(kTight);
  }
  CHECK(pushed_back);
  CHECK(pushed_right);
}

TEST_CASE("clearance between the footprint and the world", "[world][clearance]") {
  const World world({wall({{1, -5}, {1, 5}})}, {CircleObstacle{{-2, 0}, 0.5}});
  CHECK(world.clearance({0, 0, 0}, kFootprint, 10) == Approx(0.7).margin(kTight));
  CHECK(world.clearance({0, 0, std::numbers::pi / 2}, kFootprint, 10) == Approx(0.8).margin(kTight));
  CHECK(world.clearance({0, 0, std::numbers::pi}, kFootprint, 10) == Approx(0.8).margin(kTight));  // rear 0.2
  CHECK(world.clearance({0, 0, 0}, kFootprint, 0.5) == 0.5);                                       // capped
  CHECK(world.clearance({0.75, 0, 0}, kFootprint, 10) == 0.0);
  CHECK(world.clearance({-1.0, 0, 0}, kFootprint, 10) == Approx(1.0 - 0.5 - 0.2).margin(kTight));
  // Turned 45 degrees near the wall: the nearest points are the front corners' x.
  const double x = rotate({0.3, -0.2}, std::numbers::pi / 4).x;
  CHECK(world.clearance({0, 0, std::numbers::pi / 4}, kFootprint, 10) == Approx(1.0 - x).margin(kTight));
}

TEST_CASE("ground zones: the last zone containing a point applies", "[world][ground]") {
  Ground base;
  base.mu = 0.75;
  GroundZone wet{"wet", {{0, 0}, {4, 0}, {4, 2}, {0, 2}}, 0.45, std::nullopt, std::nullopt, std::nullopt};
  GroundZone slope{"ramp", {{2, 0}, {6, 0}, {6, 2}, {2, 2}}, std::nullopt, 0.05, 0.1, 0.0};
  const World world({}, {}, base, {wet, slope});
  CHECK(world.zone_at({-1, 1}) == -1);
  CHECK(world.ground_at({-1, 1}) == base);
  CHECK(world.zone_at({1, 1}) == 0);
  CHECK(world.ground_at({1, 1}).mu == 0.45);
  CHECK(world.ground_at({1, 1}).rolling_resistance == base.rolling_resistance);
  CHECK(world.zone_at({3, 1}) == 1);
  CHECK(world.ground_at({3, 1}).mu == 0.75);  // the ramp does not set mu: the base's
  CHECK(world.ground_at({3, 1}).slope == 0.1);
  CHECK(world.zone_at({5, 3}) == -1);
}

TEST_CASE("point in a non-convex polygon", "[world][ground]") {
  const std::vector<Vec2> u_shape{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  CHECK(point_in_polygon({0.5, 2}, u_shape));
  CHECK(point_in_polygon({2.5, 2}, u_shape));
  CHECK_FALSE(point_in_polygon({1.5, 2}, u_shape));
  CHECK(point_in_polygon({1.5, 0.5}, u_shape));
}

TEST_CASE("the slope as the robot feels it", "[world][ground]") {
  Ground ground;
  ground.slope = 0.1;
  ground.slope_direction = 0.0;  // uphill towards +x
  BodySlope facing_uphill = slope_in_body_frame(ground, 0.0);
  CHECK(facing_uphill.pitch == Approx(0.1).margin(kTight));
  CHECK(facing_uphill.roll == Approx(0.0).margin(kTight));
  // Facing +y, the robot's left is -x: downhill, so the ground falls to the left.
  BodySlope across = slope_in_body_frame(ground, std::numbers::pi / 2);
  CHECK(across.pitch == Approx(0.0).margin(kTight));
  CHECK(across.roll == Approx(-0.1).margin(kTight));
  BodySlope facing_down = slope_in_body_frame(ground, std::numbers::pi);
  CHECK(facing_down.pitch == Approx(-0.1).margin(kTight));
  // At 45 degrees gravity along the heading is g sin(0.1) cos(45 deg) (the vehicle model's
  // convention: headings are measured in the floor plane, docs/model.md).
  CHECK(std::sin(slope_in_body_frame(ground, std::numbers::pi / 4).pitch) ==
        Approx(std::sin(0.1) * std::sqrt(0.5)).margin(kTight));
  CHECK(std::sin(slope_in_body_frame(ground, std::numbers::pi / 4).roll) ==
        Approx(-std::sin(0.1) * std::sqrt(0.5)).margin(kTight));
}

TEST_CASE("a local query returns what the R-tree returns near the robot", "[world][index]") {
  std::vector<Wall> walls;
  for (int i = 0; i < 50; ++i) walls.push_back(wall({{double(i), -1}, {double(i) + 0.5, -1}}));
  const World world(walls, {});
  LocalQuery local(world, 1.0, 0.25);
  for (double x = 0; x < 20; x += 0.01) {
    const auto near = local.near({x, 0});
    std::vector<std::uint32_t> direct;
    world.query_box({x - 1, -1}, {x + 1, 1}, direct);
    for (std::uint32_t index : direct) REQUIRE(std::find(near.begin(), near.end(), index) != near.end());
  }
  // 20 m in 1 cm steps: refreshed about every 0.25 m, not at every step.
  CHECK(local.refreshes() <= 81);
  CHECK(local.refreshes() >= 20 / 0.26);
}
