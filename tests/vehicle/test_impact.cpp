// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <cmath>

#include "vehicle/impact.hpp"

using namespace fuzzynav::vehicle;

namespace {
// World-frame velocity of the mass centre.
Vec2 world_velocity(const State& s) {
  return {std::cos(s.yaw) * s.u - std::sin(s.yaw) * s.v, std::sin(s.yaw) * s.u + std::cos(s.yaw) * s.v};
}
// Angular momentum about a fixed world point.
double angular_momentum(const Params& p, const State& s, Vec2 about) {
  const Vec2 v = world_velocity(s);
  return p.mass * ((s.x - about.x) * v.y - (s.y - about.y) * v.x) + p.yaw_inertia * s.r;
}
double energy(const Params& p, const State& s) {
  return 0.5 * p.mass * (s.u * s.u + s.v * s.v) + 0.5 * p.yaw_inertia * s.r * s.r;
}
}  // namespace

TEST_CASE("a head-on wall impact reverses the normal velocity by the restitution", "[impact]") {
  const Params p = table_a1();
  State s;
  s.u = 1.0;
  // Wall at x = front edge, normal out of the wall towards the robot: -x.
  const Contact c{{p.footprint.front, 0.0}, {-1.0, 0.0}, 0.0};
  const ImpactResult r = apply_impact(p, s, c);
  CHECK(r.impulse_applied);
  CHECK(s.u == Approx(-p.restitution * 1.0));
  CHECK(s.v == Approx(0.0).margin(1e-15));
  CHECK(s.r == Approx(0.0).margin(1e-15));  // the impulse passes through the mass centre
  CHECK(r.normal_impulse == Approx(p.mass * (1.0 + p.restitution)));
}

TEST_CASE("an oblique corner impact: restitution at the contact, momentum about it conserved", "[impact]") {
  const Params p = table_a1();
  State s;
  s.yaw = 0.3;
  s.u = 1.2;
  s.v = 0.2;
  s.r = 0.4;
  const auto corners = footprint_corners(p, s);
  const Vec2 point = corners[0];  // front-right corner
  const Vec2 normal{-1.0, 0.0};   // a wall facing -X
  auto point_velocity = [&](const State& st) {
    const Vec2 v = world_velocity(st);
    return Vec2{v.x - st.r * (point.y - st.y), v.y + st.r * (point.x - st.x)};
  };
  const double vn_before = point_velocity(s).x * normal.x;
  REQUIRE(vn_before < -p.restitution_velocity_threshold);

  SECTION("frictionless, elastic: energy and tangential momentum conserved") {
    Params q = p;
    q.body_friction = 0.0;
    q.restitution = 1.0;
    State after = s;
    const ImpactResult r = apply_impact(q, after, Contact{point, normal, 0.0});
    CHECK(r.impulse_applied);
    CHECK(energy(q, after) == Approx(energy(q, s)).epsilon(1e-12));
    CHECK(world_velocity(after).y == Approx(world_velocity(s).y).epsilon(1e-12));  // along the wall
    CHECK(point_velocity(after).x * normal.x == Approx(-vn_before).epsilon(1e-12));
  }
  SECTION("with friction: angular momentum about the contact conserved, energy lost") {
    State after = s;
    const ImpactResult r = apply_impact(p, after, Contact{point, normal, 0.0});
    CHECK(r.impulse_applied);
    CHECK(angular_momentum(p, after, point) == Approx(angular_momentum(p, s, point)).epsilon(1e-12));
    CHECK(energy(p, after) < energy(p, s));
    CHECK(std::abs(r.tangential_impulse) <= p.body_friction * r.normal_impulse * (1.0 + 1e-12));
    if (!r.sliding) {
      CHECK(point_velocity(after).x * normal.x == Approx(-p.restitution * vn_before).epsilon(1e-12));
      CHECK(point_velocity(after).y == Approx(0.0).margin(1e-12));  // stuck
    }
  }
}

TEST_CASE("a separating contact gets no impulse, penetration is corrected to the tolerance", "[impact]") {
  const Params p = table_a1();
  State s;
  s.u = -0.5;  // moving away from the wall ahead
  const ImpactResult r = apply_impact(p, s, Contact{{p.footprint.front, 0.0}, {-1.0, 0.0}, 0.005});
  CHECK_FALSE(r.impulse_applied);
  CHECK(s.u == -0.5);
  CHECK(r.position_correction == Approx(0.005 - 0.5 * p.penetration_tolerance));
  CHECK(s.x == Approx(-(0.005 - 0.5 * p.penetration_tolerance)));
}

TEST_CASE("a slow impact is plastic", "[impact]") {
  const Params p = table_a1();
  State s;
  s.u = 0.5 * p.restitution_velocity_threshold;
  apply_impact(p, s, Contact{{p.footprint.front, 0.0}, {-1.0, 0.0}, 0.0});
  CHECK(s.u == Approx(0.0).margin(1e-15));
}

TEST_CASE("a degenerate normal is ignored", "[impact]") {
  const Params p = table_a1();
  State s;
  s.u = 1.0;
  const ImpactResult r = apply_impact(p, s, Contact{{0.3, 0.0}, {0.0, 0.0}, 0.01});
  CHECK_FALSE(r.impulse_applied);
  CHECK(s.u == 1.0);
}
