// SPDX-License-Identifier: GPL-3.0-or-later
// Closed-loop tests of the controllers on the plant model, at the control period the
// simulation uses (control::kControlPeriod, every 5th physics step of 1 ms).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "control/controller.hpp"
#include "control/dynamic_controller.hpp"
#include "control/friction_estimator.hpp"
#include "control/kinematic_controller.hpp"
#include "vehicle/impact.hpp"
#include "vehicle/model.hpp"

using namespace fuzzynav;
using control::NavigationCommand;

namespace {

struct Sample {
  double t, speed, yaw_rate, mu_estimate;
};

// A closed loop from rest: `command(t)`, `mu(t)`, an optional wall at X = wall_x(t) (normal -X,
// none when infinite). Returns a sample per control period.
std::vector<Sample> closed_loop(
    control::Controller& controller, double duration, const std::function<NavigationCommand(double)>& command,
    const std::function<double(double)>& mu = [](double) { return 0.75; },
    const std::function<double(double)>& wall_x = [](double) { return INFINITY; },
    vehicle::State* final_state = nullptr) {
  const vehicle::Params p = vehicle::table_a1();
  const double dt = 0.001;
  const int every = static_cast<int>(std::lround(control::kControlPeriod / dt));
  vehicle::State s;
  vehicle::Ground g = vehicle::nominal_ground(p);
  controller.reset(control::measure(s, 0.0));
  vehicle::Input input;
  std::vector<Sample> samples;
  bool touched = false;
  const long steps = std::lround(duration / dt);
  for (long k = 0; k < steps; ++k) {
    const double t = k * dt;
    g.mu = mu(t);
    if (k % every == 0) {
      // The bumper reports a contact during the last control period, as the simulation does.
      input = controller.update(control::measure(s, t, g.mu, touched), command(t), control::kControlPeriod);
      samples.push_back({t, s.u, s.r, controller.mu_estimate()});
      touched = false;
    }
    REQUIRE(vehicle::step(p, s, input, g) == vehicle::StepStatus::ok);
    const double wall = wall_x(t);
    if (std::isfinite(wall)) {
      for (const vehicle::Vec2& corner : vehicle::footprint_corners(p, s))
        if (corner.x > wall) {
          vehicle::apply_impact(p, s, vehicle::Contact{corner, {-1.0, 0.0}, corner.x - wall});
          touched = true;
        }
    }
  }
  if (final_state) *final_state = s;
  return samples;
}

// Mean of speed and yaw rate over [from, to).
std::pair<double, double> mean(const std::vector<Sample>& samples, double from, double to) {
  double speed = 0.0, yaw = 0.0;
  int n = 0;
  for (const Sample& s : samples)
    if (s.t >= from && s.t < to) speed += s.speed, yaw += s.yaw_rate, ++n;
  return {speed / n, yaw / n};
}

const NavigationCommand kStep{2.0, 1.0};

}  // namespace

TEST_CASE("controllers are chosen by name, an unknown name lists the valid ones", "[control]") {
  const vehicle::Params p = vehicle::table_a1();
  CHECK(control::make_controller("kinematic", p)->name() == "kinematic");
  CHECK(control::make_controller("dynamic", p)->name() == "dynamic");
  try {
    control::make_controller("pid", p);
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("kinematic, dynamic") != std::string::npos);
  }
}

TEST_CASE("the kinematic wheel speeds invert eq. 2", "[control]") {
  const vehicle::Params p = vehicle::table_a1();
  const vehicle::Input w = control::kinematic_wheel_speeds(p, {1.3, -0.7});
  // Eq. 2: V = r_t (w1 + w2) / 2, yaw rate = r_t (w1 - w2) / b, wheel 1 = right.
  CHECK(p.wheel_radius * (w.omega_right + w.omega_left) / 2.0 == Approx(1.3));
  CHECK(p.wheel_radius * (w.omega_right - w.omega_left) / p.track == Approx(-0.7));
}

TEST_CASE("a step to 2 m/s and 1 rad/s: dynamic within 2 %, kinematic short by slip", "[control]") {
  const vehicle::Params p = vehicle::table_a1();
  for (double mu : {0.75, 0.45}) {
    auto kinematic = control::make_controller("kinematic", p);
    auto dynamic = control::make_controller("dynamic", p);
    const auto k = closed_loop(
        *kinematic, 8.0, [](double) { return kStep; }, [mu](double) { return mu; });
    const auto d = closed_loop(
        *dynamic, 8.0, [](double) { return kStep; }, [mu](double) { return mu; });
    const auto [k_speed, k_yaw] = mean(k, 6.0, 8.0);
    const auto [d_speed, d_yaw] = mean(d, 6.0, 8.0);
    const double k_speed_error = std::abs(k_speed - kStep.speed) / kStep.speed;
    const double k_yaw_error = std::abs(k_yaw - kStep.yaw_rate) / kStep.yaw_rate;
    const double d_speed_error = std::abs(d_speed - kStep.speed) / kStep.speed;
    const double d_yaw_error = std::abs(d_yaw - kStep.yaw_rate) / kStep.yaw_rate;
    INFO("mu " << mu << ": kinematic errors " << k_speed_error << " " << k_yaw_error << ", dynamic "
               << d_speed_error << " " << d_yaw_error);
    CHECK(d_speed_error < 0.02);  // issue 7's 2 %
    CHECK(d_yaw_error < 0.02);
    CHECK(d_speed_error < k_speed_error);
    CHECK(d_yaw_error < k_yaw_error);
    // The kinematic robot falls short: traction needs slip, and turning needs slip angles.
    CHECK(k_speed < kStep.speed);
    CHECK(k_yaw < kStep.yaw_rate);
    CHECK(k_speed_error > 0.005);
  }
}

TEST_CASE("the friction estimator converges after mu drops from 0.75 to 0.45", "[control][estimator]") {
  const vehicle::Params p = vehicle::table_a1();
  auto dynamic = control::make_controller("dynamic", p);
  const double drop = 4.0;
  const auto samples = closed_loop(
      *dynamic, 8.0,
      [](double) {
        return NavigationCommand{1.0, 0.5};
      },
      [drop](double t) { return t < drop ? 0.75 : 0.45; });
  // Before the drop the estimate has settled on 0.75.
  double before = 0.0;
  for (const Sample& s : samples)
    if (s.t < drop) before = s.mu_estimate;
  CHECK(before == Approx(0.75).epsilon(0.02));
  // Time after the drop from which the estimate stays within 5 % of 0.45.
  double settled = -1.0;
  for (const Sample& s : samples) {
    if (s.t < drop) continue;
    const bool inside = std::abs(s.mu_estimate - 0.45) < 0.05 * 0.45;
    if (inside && settled < 0.0) settled = s.t - drop;
    if (!inside) settled = -1.0;
  }
  INFO("settled " << settled << " s after the drop");
  REQUIRE(settled >= 0.0);
  CHECK(settled < 1.0);  // documented in docs/control.md (forgetting time constant 0.5 s)
}

TEST_CASE("the ground-truth ablation feeds the true mu", "[control][estimator]") {
  const vehicle::Params p = vehicle::table_a1();
  control::ControllerOptions options;
  options.friction = control::FrictionSource::ground_truth;
  auto dynamic = control::make_controller("dynamic", p, options);
  const auto samples = closed_loop(
      *dynamic, 1.0, [](double) { return kStep; }, [](double t) { return t < 0.5 ? 0.75 : 0.3; });
  CHECK(samples.back().mu_estimate == 0.3);
}

TEST_CASE("held against a wall, then released: no wind-up, no overshoot", "[control]") {
  const vehicle::Params p = vehicle::table_a1();
  for (const char* name : {"dynamic", "kinematic"}) {
    auto controller = control::make_controller(name, p);
    const double release = 3.0;
    // The wall stands 0.5 m ahead of the front edge until `release`, then is gone.
    const double wall = p.footprint.front + 0.5;
    vehicle::State final_state;
    const auto samples = closed_loop(
        *controller, 8.0,
        [](double) {
          return NavigationCommand{1.0, 0.0};
        },
        [](double) { return 0.75; }, [=](double t) { return t < release ? wall : INFINITY; }, &final_state);
    double held = 0.0, peak = 0.0, mu_low = 1.0;
    for (const Sample& s : samples) {
      if (s.t > 2.0 && s.t < release) held = std::max(held, std::abs(s.speed));
      if (s.t < release) mu_low = std::min(mu_low, s.mu_estimate);
      if (s.t >= release) peak = std::max(peak, s.speed);
    }
    const auto [settled, yaw] = mean(samples, 7.0, 8.0);
    INFO(name << ": speed while held " << held << ", peak after release " << peak << ", settled " << settled);
    CHECK(held < 0.05);  // pinned at the wall (the plastic contact absorbs the push)
    // The wall's force is no tire force: with the bumper signal the estimate does not read it
    // as low friction (it holds within the 2 % it had before the wall).
    CHECK(mu_low > 0.73);
    // No overshoot: the released robot never exceeds the reference by more than the
    // tracking tolerance of issue 7 (2 %); a wound-up reference would overshoot by far more.
    CHECK(peak < 1.0 * 1.02);
    CHECK(std::isfinite(final_state.x));
    if (std::string(name) == "dynamic") CHECK(settled == Approx(1.0).epsilon(0.02));
  }
}

TEST_CASE("no NaN at standstill, with a zero reference, or reversing", "[control]") {
  const vehicle::Params p = vehicle::table_a1();
  for (const char* name : {"kinematic", "dynamic"}) {
    auto controller = control::make_controller(name, p);
    vehicle::State final_state;
    // Zero, forward, reverse through zero, turn on the spot, zero again.
    const auto samples = closed_loop(
        *controller, 10.0,
        [](double t) {
          if (t < 1.0) return NavigationCommand{0.0, 0.0};
          if (t < 3.0) return NavigationCommand{1.0, 0.0};
          if (t < 5.0) return NavigationCommand{-1.0, 0.5};
          if (t < 7.0) return NavigationCommand{0.0, 1.5};
          return NavigationCommand{0.0, 0.0};
        },
        [](double) { return 0.45; }, [](double) { return INFINITY; }, &final_state);
    for (const Sample& s : samples) {
      REQUIRE(std::isfinite(s.speed));
      REQUIRE(std::isfinite(s.yaw_rate));
      REQUIRE(std::isfinite(s.mu_estimate));
    }
    CHECK(vehicle::is_finite(final_state));
    CHECK(controller->numeric_faults() == 0);
    // Standing still with a zero reference at the end (1 mm/s: the viscous low-speed tire).
    CHECK(std::abs(final_state.u) < 1e-3);
    CHECK(std::abs(final_state.r) < 1e-3);
    const auto [reverse_speed, reverse_yaw] = mean(samples, 4.5, 5.0);
    CHECK(reverse_speed < -0.9);  // it does reverse
  }
}

TEST_CASE("a non-finite measurement is a counted fault with a finite command", "[control]") {
  const vehicle::Params p = vehicle::table_a1();
  for (const char* name : {"kinematic", "dynamic"}) {
    auto controller = control::make_controller(name, p);
    controller->reset(control::measure(vehicle::State{}, 0.0));
    control::Measurement bad = control::measure(vehicle::State{}, 0.0);
    bad.u = std::nan("");
    NavigationCommand command{1.0, std::nan("")};
    const vehicle::Input input = controller->update(bad, command, control::kControlPeriod);
    CHECK(std::isfinite(input.omega_right));
    CHECK(std::isfinite(input.omega_left));
    CHECK(controller->numeric_faults() == 1);
  }
}

TEST_CASE("random states and commands never give a non-finite command or state", "[control][robustness]") {
  const vehicle::Params p = vehicle::table_a1();
  std::uint64_t seed = 0x9E3779B97F4A7C15ull;
  auto uniform = [&](double lo, double hi) {  // splitmix64: reproducible, no <random> state
    seed += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = seed;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * static_cast<double>(z >> 11) / 9007199254740992.0;
  };
  for (const char* name : {"kinematic", "dynamic"}) {
    auto controller = control::make_controller(name, p);
    for (int trial = 0; trial < 300; ++trial) {
      vehicle::State s;
      s.yaw = uniform(-10, 10);
      s.u = uniform(-3, 3);
      s.v = uniform(-1, 1);
      s.r = uniform(-4, 4);
      s.omega_right = uniform(-80, 80);
      s.omega_left = uniform(-80, 80);
      s.caster_front = uniform(-3.14, 3.14);
      s.caster_rear = uniform(-3.14, 3.14);
      vehicle::Ground g = vehicle::nominal_ground(p);
      g.mu = uniform(0.1, 1.2);
      g.slope_x = uniform(-0.3, 0.3);
      controller->reset(control::measure(s, 0.0));
      const NavigationCommand command{uniform(-1, 3), uniform(-2, 2)};
      vehicle::Input input;
      for (int k = 0; k < 200; ++k) {  // 0.2 s
        if (k % 5 == 0) {
          input = controller->update(control::measure(s, k * 0.001, g.mu), command, control::kControlPeriod);
          REQUIRE(std::isfinite(input.omega_right));
          REQUIRE(std::isfinite(input.omega_left));
          REQUIRE(std::isfinite(controller->mu_estimate()));
        }
        REQUIRE(vehicle::step(p, s, input, g) == vehicle::StepStatus::ok);
      }
    }
    CHECK(controller->numeric_faults() == 0);
  }
}

TEST_CASE("the friction estimator ignores samples while the bumper reports a contact",
          "[control][estimator]") {
  const vehicle::Params p = vehicle::table_a1();
  control::FrictionEstimator estimator(p, 0.75, 0.5);
  vehicle::State s;
  s.u = 1.0;
  s.omega_right = s.omega_left = 1.2 / p.wheel_radius;  // 17 % traction slip: well excited
  estimator.reset(control::measure(s, 0.0), 0.75);
  // A wall holds the robot back: the speed drops although the tires pull, which read as
  // tire forces would mean a negative friction coefficient.
  for (int k = 1; k <= 100; ++k) {
    s.u = std::max(0.2, 1.0 - 0.5 * k * control::kControlPeriod);
    estimator.update(control::measure(s, k * control::kControlPeriod, std::nan(""), true),
                     control::kControlPeriod);
  }
  CHECK(estimator.mu() == 0.75);
  // Without the bumper signal the same samples drag the estimate down (to its floor).
  control::FrictionEstimator fooled(p, 0.75, 0.5);
  s.u = 1.0;
  fooled.reset(control::measure(s, 0.0), 0.75);
  for (int k = 1; k <= 100; ++k) {
    s.u = std::max(0.2, 1.0 - 0.5 * k * control::kControlPeriod);
    fooled.update(control::measure(s, k * control::kControlPeriod), control::kControlPeriod);
  }
  CHECK(fooled.mu() < 0.1);
}
