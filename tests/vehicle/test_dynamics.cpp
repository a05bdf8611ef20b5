// SPDX-License-Identifier: GPL-3.0-or-later
// Physics tests of the plant. Each expected value is computed here from the paper's formulas
// and Table A1, not read from the model.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "vehicle/dynamics.hpp"
#include "vehicle/model.hpp"

using namespace fuzzynav::vehicle;

namespace {

constexpr double kPi = std::numbers::pi;

// Eq. 19 written out again for the tests.
double pacejka(double B, double C, double D, double E, double u) {
  const double bu = B * u;
  return D * std::sin(C * std::atan(bu - E * (bu - std::atan(bu))));
}

// Longitudinal tire force of one powered wheel at slip ratio `slip` (fraction), friction mu and
// load fz: D scaled by mu / 0.75 and fz / F_nominal, slip in percent (PAPER-NOTES).
double traction(const Params& p, double slip, double mu, double fz) {
  const double D = p.longitudinal.D * (mu / p.nominal_friction) * (fz / p.nominal_load);
  return pacejka(p.longitudinal.B, p.longitudinal.C, D, p.longitudinal.E, 100.0 * slip);
}

// Bisection for an increasing function's root on [lo, hi].
double solve(const std::function<double(double)>& f, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

State run(const Params& p, State s, const Input& in, const Ground& g, double duration, double dt,
          Integrator integrator = Integrator::rk4) {
  const long steps = std::lround(duration / dt);
  for (long k = 0; k < steps; ++k) REQUIRE(step(p, s, in, g, dt, integrator) == StepStatus::ok);
  return s;
}

double powered_wheel_load(const Params& p) { return 0.528 * p.mass * p.gravity / 2.0; }

}  // namespace

TEST_CASE("straight driving settles where traction equals drag plus rolling resistance", "[dynamics]") {
  const Params p = table_a1();
  const Ground g = nominal_ground(p);
  const double omega = 20.0;
  const double surface = p.wheel_radius * omega;  // 1 m/s
  // Traction slip (r w - u) / (r w) of both wheels balances K_x u^2 + f_r m g (all four wheels).
  const double u_expected = solve(
      [&](double u) {
        return p.drag_x * u * u + p.rolling_resistance * p.mass * p.gravity -
               2.0 * traction(p, (surface - u) / surface, g.mu, powered_wheel_load(p));
      },
      0.5, surface);
  const State s = run(p, State{}, Input{omega, omega}, g, 20.0, 0.001);
  // 20 s is 400 servo time constants; the residual is the integrator's round-off.
  CHECK(s.u == Approx(u_expected).margin(1e-7));
  CHECK(u_expected < 1.0);
  CHECK(u_expected > 0.99);  // "just under 1 m/s": 0.4 % slip
  CHECK(std::abs(s.y) < 1e-12);
  CHECK(std::abs(s.yaw) < 1e-12);
}

TEST_CASE("coast-down with the motors off follows drag and rolling resistance", "[dynamics]") {
  Params p = table_a1();
  p.motor_torque_limit = 0.0;  // motors off: the wheels roll free
  const Ground g = nominal_ground(p);
  State s;
  s.u = 1.5;
  s.omega_right = s.omega_left = s.u / p.wheel_radius;
  // (m + 2 J / r^2) du/dt = -(K_x u^2 + F_r): the free wheels' inertia coasts with the body.
  const double mass = p.mass + 2.0 * p.wheel_inertia / (p.wheel_radius * p.wheel_radius);
  const double rolling = p.rolling_resistance * p.mass * p.gravity;
  const double k = std::sqrt(p.drag_x / rolling);
  const double u_end = 0.5;
  const double t_expected =
      mass / std::sqrt(p.drag_x * rolling) * (std::atan(k * s.u) - std::atan(k * u_end));
  double t = 0.0;
  const double dt = 0.001;
  while (s.u > u_end) {
    REQUIRE(step(p, s, Input{}, g, dt, Integrator::rk4) == StepStatus::ok);
    t += dt;
  }
  // The tire needs a small slip to decelerate the wheels; its effect is far below one step.
  CHECK(t == Approx(t_expected).margin(2.0 * dt));
}

TEST_CASE("spin in place: symmetric casters give no translation, Table A1's a bounded wobble", "[dynamics]") {
  const Ground g = nominal_ground(table_a1());
  const Input spin{10.0, -10.0};
  SECTION("symmetric casters") {
    Params p = table_a1();
    p.rear_caster_distance = p.front_caster_distance;
    State start;
    start.caster_rear = -kPi;  // point-symmetric casters: the rear one trails the other way
    State s = run(p, start, spin, g, 10.0, 0.001);
    CHECK(std::hypot(s.x, s.y) < 1e-9);  // exact by symmetry up to round-off
    CHECK(s.r > 2.5);                    // it does spin: r_t * 20 / b = 2.78 rad/s without slip
  }
  SECTION("Table A1 casters") {
    const Params p = table_a1();
    // The casters' loads differ (l_f != l_r), so their rolling resistance leaves a net body-y
    // force F = f_r (Fz_rear - Fz_front) that turns with the body: the mass centre circles with
    // radius about F / (m r^2).
    const double caster_load = (1.0 - 0.528) * p.mass * p.gravity;
    const double span = p.front_caster_distance + p.rear_caster_distance;
    const double net =
        p.rolling_resistance * caster_load * (p.front_caster_distance - p.rear_caster_distance) / span;
    const double yaw_rate = 2.0 * p.wheel_radius * 10.0 / p.track;
    const double radius = std::abs(net) / (p.mass * yaw_rate * yaw_rate);
    State s;
    double worst = 0.0;
    for (int k = 0; k < 10000; ++k) {
      REQUIRE(step(p, s, spin, g) == StepStatus::ok);
      worst = std::max(worst, std::hypot(s.x, s.y));
    }
    // The start-up transient adds to the circle; 3 radii bound it (and is still < 1 mm).
    CHECK(worst < 3.0 * radius);
    CHECK(worst < 1e-3);
  }
}

TEST_CASE("swapping the wheel speeds mirrors the trajectory", "[dynamics]") {
  const Params p = table_a1();
  const Ground g = nominal_ground(p);
  const State a = run(p, State{}, Input{30.0, 18.0}, g, 5.0, 0.001);
  const State b = run(p, State{}, Input{18.0, 30.0}, g, 5.0, 0.001);
  // Mirror in the x-z plane: x same, y, yaw, v, r and caster angles negated. Round-off only.
  CHECK(b.x == Approx(a.x).epsilon(1e-12));
  CHECK(b.y == Approx(-a.y).epsilon(1e-12));
  CHECK(b.yaw == Approx(-a.yaw).epsilon(1e-12));
  CHECK(b.v == Approx(-a.v).epsilon(1e-9).margin(1e-15));
  CHECK(b.omega_right == Approx(a.omega_left).epsilon(1e-12));
  CHECK(b.caster_front == Approx(-a.caster_front).margin(1e-12));
  CHECK(std::abs(a.yaw) > 1.0);  // the run does turn
}

TEST_CASE("peak acceleration scales with mu (0.45 vs 0.75)", "[dynamics]") {
  const Params p = table_a1();
  auto peak = [&](double mu, double& speed_at_peak) {
    Ground g = nominal_ground(p);
    g.mu = mu;
    State s;
    double best = 0.0;
    // Fine steps (0.1 ms) so that the sampled slip sweep does not miss the top of the curve.
    for (int k = 0; k < 30000; ++k) {
      const Outputs o = evaluate(p, s, Input{60.0, 60.0}, g);
      if (o.u_dot > best) best = o.u_dot, speed_at_peak = s.u;
      REQUIRE(step(p, s, Input{60.0, 60.0}, g, 1e-4, Integrator::rk4) == StepStatus::ok);
    }
    return best;
  };
  for (double mu : {0.45, 0.75}) {
    double u = 0.0;
    const double measured = peak(mu, u);
    // At the peak of eq. 19 each wheel gives D * mu / 0.75 * Fz / F_nominal, against drag and
    // the rolling resistance of all four wheels, which near standstill is regularised by the
    // smooth sign x (3 - x^2) / 2 of x = u / v_eps (the wheels spin up faster than the body).
    const double d_peak = p.longitudinal.D * mu / 0.75 * powered_wheel_load(p) / p.nominal_load;
    const double x = std::min(1.0, u / p.slip_velocity_floor);
    const double rolling = p.rolling_resistance * p.mass * p.gravity * 0.5 * x * (3.0 - x * x);
    const double expected = (2.0 * d_peak - rolling - p.drag_x * u * u) / p.mass;
    INFO("mu = " << mu << ", speed at the peak " << u);
    // The discrete run samples the slip sweep every 1 ms; near the flat peak 0.2 % covers it.
    CHECK(measured == Approx(expected).epsilon(2e-3));
    CHECK(measured <= expected * (1.0 + 1e-9));
  }
  double u1 = 0.0, u2 = 0.0;
  const double ratio = peak(0.45, u1) / peak(0.75, u2);
  // Traction scales with mu; the (small, regularised) rolling resistance does not: within 3 %.
  CHECK(ratio == Approx(0.45 / 0.75).epsilon(0.03));
}

TEST_CASE("on a slope the held wheels hold below the friction limit and slide above it", "[dynamics]") {
  const Params p = table_a1();
  SECTION("hold: 5 degrees at mu = 0.75 creeps only as the regularisation predicts") {
    Ground g = nominal_ground(p);
    g.slope_x = 5.0 * kPi / 180.0;
    const State s = run(p, State{}, Input{}, g, 5.0, 0.001);
    // At |u| < v_eps the slip is -u / v_eps (wheels held at 0): the creep speed balances
    // gravity against the wheels' force and the rolling resistance's smooth sign.
    const double normal = p.mass * p.gravity * std::cos(g.slope_x);
    const double fz_wheel = 0.5 * 0.528 * normal;
    const double floor = p.slip_velocity_floor;
    const double creep = -solve(
        [&](double c) {  // c = -u > 0
          const double x = c / floor;
          const double rolling = p.rolling_resistance * normal * 0.5 * x * (3.0 - x * x);
          return 2.0 * traction(p, x, g.mu, fz_wheel) + rolling - p.mass * p.gravity * std::sin(g.slope_x);
        },
        0.0, floor);
    CHECK(s.u == Approx(creep).epsilon(1e-4));  // settled: 5 s is many slip time constants
    CHECK(std::abs(s.u) < 0.01);                // it holds (creeps under 1 cm/s)
  }
  SECTION("slide: 20 degrees at mu = 0.45 accelerates as locked wheels predict") {
    Ground g = nominal_ground(p);
    g.mu = 0.45;
    g.slope_x = 20.0 * kPi / 180.0;
    const State s = run(p, State{}, Input{}, g, 2.0, 0.001);
    const Outputs o = evaluate(p, s, Input{}, g);
    // Locked wheels (slip -100 %) give |Fx| = D sin(C atan(100 B)) each, uphill; drag and all
    // rolling resistance act uphill too while it slides down.
    const double normal = p.mass * p.gravity * std::cos(g.slope_x);
    const double fz_wheel = 0.5 * 0.528 * normal;
    const double wheels = 2.0 * traction(p, 1.0, g.mu, fz_wheel);
    const double expected = (-p.mass * p.gravity * std::sin(g.slope_x) + wheels +
                             p.rolling_resistance * normal + p.drag_x * s.u * s.u) /
                            p.mass;
    CHECK(s.u < -1.0);                                 // sliding down
    CHECK(s.omega_right == Approx(0.0).margin(1e-3));  // the servo keeps the wheels locked
    // The servo holds omega within 1e-3 rad/s, so the slip is -100 % to 0.005 %.
    CHECK(o.u_dot == Approx(expected).epsilon(1e-4));
  }
}

TEST_CASE("without drive the energy never grows", "[dynamics]") {
  Params p = table_a1();
  p.motor_torque_limit = 0.0;
  const Ground g = nominal_ground(p);
  State spinning_slide;
  spinning_slide.u = 1.2;
  spinning_slide.v = -0.6;
  spinning_slide.r = 2.0;
  spinning_slide.omega_right = 40.0;
  spinning_slide.omega_left = -10.0;
  spinning_slide.caster_front = 1.0;
  spinning_slide.caster_rear = -2.5;
  State reversing;
  reversing.u = -1.0;
  reversing.r = -0.5;
  State wheels_only;
  wheels_only.omega_right = wheels_only.omega_left = 30.0;
  for (Integrator integrator : {Integrator::rk4, Integrator::semi_implicit_euler}) {
    for (State s : {spinning_slide, reversing, wheels_only}) {
      double energy = kinetic_energy(p, s);
      const double start = energy;
      for (int k = 0; k < 8000; ++k) {
        REQUIRE(step(p, s, Input{}, g, 0.001, integrator) == StepStatus::ok);
        const double now = kinetic_energy(p, s);
        INFO("step " << k << " integrator " << name_of(integrator));
        // Round-off of a sum of terms of size `start`: 1e-12 relative.
        REQUIRE(now <= energy + 1e-12 * start);
        energy = now;
      }
      CHECK(energy < 0.05 * start);  // and it does dissipate
    }
  }
}

TEST_CASE("the trajectory converges as dt halves (RK4 ~4th order, semi-implicit Euler 1st)", "[dynamics]") {
  const Params p = table_a1();
  const Ground g = nominal_ground(p);
  // A turn that stays away from the model's C1-only points: both wheels in traction (no slip
  // sign change), all speeds above v_eps, the servo unsaturated, the friction ellipse inactive
  // and v (drag v|v|) never crossing zero. Across such a point RK4 loses orders (measured:
  // 0.8-1.7 when the start has the ellipse active, docs/model.md).
  State start;
  start.u = 1.25;
  start.v = -0.035;
  start.r = 1.05;
  start.omega_right = 30.0;
  start.omega_left = 22.0;
  const Input turn{30.0, 22.0};
  auto position = [&](double dt, Integrator integrator) {
    const State s = run(p, start, turn, g, 1.0, dt, integrator);
    return std::array<double, 3>{s.x, s.y, s.yaw};
  };
  auto error = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  };
  const auto reference = position(1.0 / 16000.0, Integrator::rk4);
  for (Integrator integrator : {Integrator::rk4, Integrator::semi_implicit_euler}) {
    const double e1 = error(position(0.004, integrator), reference);
    const double e2 = error(position(0.002, integrator), reference);
    const double e3 = error(position(0.001, integrator), reference);
    const double order_a = std::log2(e1 / e2);
    const double order_b = std::log2(e2 / e3);
    INFO(name_of(integrator) << " errors " << e1 << " " << e2 << " " << e3 << " orders " << order_a << " "
                             << order_b);
    if (integrator == Integrator::rk4) {
      CHECK(order_a > 3.5);  // 4 in theory (measured 4.1)
      CHECK(order_b > 3.5);
    } else {
      CHECK(order_b > 0.8);  // 1 in theory
      CHECK(order_b < 1.3);
    }
    CHECK(e3 < e2);
  }
}

TEST_CASE("RK4 and semi-implicit Euler agree at 1 ms", "[dynamics]") {
  const Params p = table_a1();
  const Ground g = nominal_ground(p);
  const State a = run(p, State{}, Input{25.0, 15.0}, g, 3.0, 0.001, Integrator::rk4);
  const State b = run(p, State{}, Input{25.0, 15.0}, g, 3.0, 0.001, Integrator::semi_implicit_euler);
  // First-order error of ~dt * speed * duration: a few mm.
  CHECK(std::hypot(a.x - b.x, a.y - b.y) < 0.01);
}

TEST_CASE("at rest nothing moves and nothing divides by zero", "[dynamics]") {
  const Params p = table_a1();
  const StateVector d = derivatives(p, State{}, Input{}, nominal_ground(p));
  CHECK(d.allFinite());
  CHECK(d.norm() == 0.0);
  State s = run(p, State{}, Input{}, nominal_ground(p), 1.0, 0.001);
  CHECK(s.x == 0.0);
  CHECK(s.u == 0.0);
}

TEST_CASE("a non-finite input is a counted fault, not a crash or a NaN state", "[dynamics]") {
  const Params p = table_a1();
  State s;
  s.u = 0.3;
  const State before = s;
  CHECK(step(p, s, Input{std::nan(""), 0.0}, nominal_ground(p)) == StepStatus::non_finite);
  CHECK(s.u == before.u);
}

TEST_CASE("the lateral slope shifts load to the lower wheel", "[dynamics]") {
  const Params p = table_a1();
  Ground g = nominal_ground(p);
  g.slope_y = 10.0 * kPi / 180.0;  // the floor rises to the left: the right wheel is lower
  const Outputs o = evaluate(p, State{}, Input{}, g);
  const double transfer = p.mass * p.gravity * std::sin(g.slope_y) * p.mass_centre_height / p.track;
  const double base = 0.5 * 0.528 * p.mass * p.gravity * std::cos(g.slope_y);
  CHECK(o.wheels[kRight].fz == Approx(base + transfer).epsilon(1e-12));
  CHECK(o.wheels[kLeft].fz == Approx(base - transfer).epsilon(1e-12));
  CHECK(o.gravity_y == Approx(-p.mass * p.gravity * std::sin(g.slope_y)).epsilon(1e-12));
}

TEST_CASE("a caster trails: it aligns as tan(delta/2) decays, its lateral force only while misaligned",
          "[dynamics][caster]") {
  const Params p = table_a1();
  const Ground g = nominal_ground(p);
  State s;
  s.u = 1.0;
  s.omega_right = s.omega_left = s.u / p.wheel_radius;
  s.caster_front = 0.5;
  const Outputs before = evaluate(p, s, Input{20.0, 20.0}, g);
  // Misaligned: its rolling resistance has a body-y part -f_r Fz sin(delta).
  CHECK(before.casters[kFront].force_y ==
        Approx(-g.rolling_resistance * before.casters[kFront].fz * std::sin(0.5)).epsilon(1e-12));
  CHECK(before.casters[kRear].force_y == 0.0);
  // Driving straight (u ~ 1 m/s, r ~ 0), d(delta)/dt = -u sin(delta) / d, whose solution is
  // tan(delta/2) = tan(delta0/2) exp(-u t / d).
  const double t = 0.05;
  const State after = run(p, s, Input{20.0, 20.0}, g, t, 1e-4);
  // Over the 50 ms u drops by 0.4 % (the caster's own drag) and |r| stays below 1e-3 rad/s,
  // which shifts delta by about 0.2 %: 0.5 % covers it.
  const double expected = 2.0 * std::atan(std::tan(0.25) * std::exp(-s.u * t / p.caster_trail));
  CHECK(after.caster_front == Approx(expected).epsilon(0.005));
  const State aligned = run(p, s, Input{20.0, 20.0}, g, 1.0, 0.001);
  CHECK(std::abs(aligned.caster_front) < 1e-9);
  CHECK(std::abs(evaluate(p, aligned, Input{20.0, 20.0}, g).casters[kFront].force_y) < 1e-9);
}

TEST_CASE("reversing flips the casters round", "[dynamics][caster]") {
  const Params p = table_a1();
  State s;
  s.u = -0.5;
  s.omega_right = s.omega_left = s.u / p.wheel_radius;
  s.caster_front = 0.01;
  s.caster_rear = -0.01;
  const State after = run(p, s, Input{-10.0, -10.0}, nominal_ground(p), 2.0, 0.001);
  // Trailing behind a pivot that moves backwards means pointing backwards: |delta| = pi.
  CHECK(std::abs(std::abs(after.caster_front) - kPi) < 1e-6);
  CHECK(std::abs(std::abs(after.caster_rear) - kPi) < 1e-6);
}

TEST_CASE("a tilted plane: gravity along the heading is m g sin(slope) cos(heading - uphill)", "[dynamics]") {
  const Params p = table_a1();
  const double slope = 0.3, uphill = 0.7;
  const Ground g = tilted_plane(0.75, 0.02, slope, uphill);
  for (double heading : {0.7, 0.7 + kPi / 2, 2.0, -1.0}) {
    State s;
    s.yaw = heading;
    const Outputs o = evaluate(p, s, Input{}, g);
    const double weight = p.mass * p.gravity;
    CHECK(o.gravity_x == Approx(-weight * std::sin(slope) * std::cos(heading - uphill)).margin(1e-12));
    // Rising to the left (uphill 90 degrees counter-clockwise of the heading) is gamma_y > 0.
    CHECK(o.gravity_y == Approx(weight * std::sin(slope) * std::sin(heading - uphill)).margin(1e-12));
    // The normal load is m g cos(slope) whatever the heading.
    double fz = o.wheels[0].fz + o.wheels[1].fz + o.casters[0].fz + o.casters[1].fz;
    CHECK(fz == Approx(weight * std::cos(slope)).epsilon(1e-12));
  }
}
