// SPDX-License-Identifier: GPL-3.0-or-later
#include "control/dynamic_controller.hpp"

#include <algorithm>
#include <cmath>

#include "vehicle/tire.hpp"

namespace fuzzynav::control {
namespace {

// Stay this far below the peak of eq. 19: on the monotone branch with a margin, so that a
// slightly optimistic mu estimate does not push the tire over the top.
constexpr double kTractionMargin = 0.95;
// The largest wheel speed the controller commands (3 m/s at the tire is 60 rad/s).
constexpr double kWheelSpeedLimit = 200.0;
// The pose errors never exceed these (a leash on top of the re-anchoring).
constexpr double kAlongErrorLimit = 0.02;    // m
constexpr double kHeadingErrorLimit = 0.05;  // rad

bool finite(const Measurement& m) {
  return std::isfinite(m.u) && std::isfinite(m.v) && std::isfinite(m.r) && std::isfinite(m.omega_right) &&
         std::isfinite(m.omega_left);
}

// Caster headings are not measured: the model assumes them trailing their pivot's velocity.
vehicle::State model_state(const vehicle::Params& p, const Measurement& m) {
  vehicle::State s;
  s.u = m.u;
  s.v = m.v;
  s.r = m.r;
  s.omega_right = m.omega_right;
  s.omega_left = m.omega_left;
  const double front_vy = m.v + m.r * p.front_caster_distance;
  const double rear_vy = m.v - m.r * p.rear_caster_distance;
  s.caster_front = (m.u == 0.0 && front_vy == 0.0) ? 0.0 : std::atan2(front_vy, m.u);
  s.caster_rear = (m.u == 0.0 && rear_vy == 0.0) ? 0.0 : std::atan2(rear_vy, m.u);
  return s;
}

}  // namespace

DynamicController::DynamicController(const vehicle::Params& params, const ControllerOptions& options)
    : params_(params),
      options_(options),
      gains_(pole_placement(options.pd_frequency_hz, options.pd_damping)),
      estimator_(params, options.initial_mu, options.estimator_time_constant),
      mu_(options.initial_mu),
      servo_decay_(std::exp(-options.servo_lead_time / params.servo_time_constant)) {}

void DynamicController::reset(const Measurement& m) {
  estimator_.reset(m, options_.initial_mu);
  mu_ = options_.initial_mu;
  along_error_ = 0.0;
  heading_error_ = 0.0;
  saturated_ = false;
  last_ = finite(m) ? vehicle::Input{m.omega_right, m.omega_left} : vehicle::Input{};
  diagnostics_ = {};
}

vehicle::Input DynamicController::update(const Measurement& m, const NavigationCommand& command, double dt) {
  if (!finite(m) || !std::isfinite(command.speed) || !std::isfinite(command.yaw_rate) || !(dt > 0.0) ||
      !std::isfinite(dt)) {
    ++faults_;
    return last_;
  }
  const vehicle::Params& p = params_;
  estimator_.update(m, dt);
  mu_ = (options_.friction == FrictionSource::ground_truth && std::isfinite(m.true_mu) && m.true_mu > 0.0)
            ? m.true_mu
            : estimator_.mu();

  // Eq. 21 with a reference pose q0 that integrates the navigator's speed and yaw rate. The
  // pose error is kept in the body frame: along x (what the speed can correct) and in heading;
  // the lateral part is dropped every period (a 2WD robot cannot be pushed sideways). The
  // reference re-anchors at the measured pose (error := 0) whenever the robot cannot follow
  // (speed error beyond its band, or the traction limit cut the last allocation), so it
  // cannot wind up while the robot is blocked.
  const double speed_error = m.u - command.speed;
  const double yaw_rate_error = m.r - command.yaw_rate;
  along_error_ += speed_error * dt;
  heading_error_ += yaw_rate_error * dt;
  if (std::abs(speed_error) > options_.speed_band || saturated_) along_error_ = 0.0;
  if (std::abs(yaw_rate_error) > options_.yaw_rate_band || saturated_) heading_error_ = 0.0;
  along_error_ = std::clamp(along_error_, -kAlongErrorLimit, kAlongErrorLimit);
  heading_error_ = std::clamp(heading_error_, -kHeadingErrorLimit, kHeadingErrorLimit);
  // q-hat of eq. 21 (the navigator's outputs are piecewise constant: no q0-double-dot beyond
  // the rotating frame's, which the Coriolis terms below carry).
  const double accel_x = -gains_.kd * speed_error - gains_.kp * along_error_;
  const double accel_yaw = -gains_.kd * yaw_rate_error - gains_.kp * heading_error_;

  // The plant model at the measured state and the estimated friction gives the resistances
  // (F_w of eq. 14), the caster forces (a disturbance for eq. 24) and the lateral tire forces.
  const vehicle::Ground ground{mu_, p.rolling_resistance, 0.0, 0.0};
  const vehicle::State state = model_state(p, m);
  const vehicle::Outputs o = vehicle::evaluate(p, state, vehicle::Input{m.omega_right, m.omega_left}, ground);
  const double half_track = 0.5 * p.track;
  const double wheel_y[2] = {-half_track, half_track};
  double rolling_x = 0.0, resist_moment = 0.0, aligning = 0.0;
  for (int i = 0; i < 2; ++i) {
    rolling_x += o.wheels[i].rolling_force;
    resist_moment += -wheel_y[i] * o.wheels[i].rolling_force;
    aligning += o.wheels[i].aligning_torque;
  }
  const double caster_fx = o.casters[0].force_x + o.casters[1].force_x;
  const double caster_fy3 = o.casters[0].force_y, caster_fy4 = o.casters[1].force_y;

  // Eq. 21-22 in the body frame: tau = H q-hat + h - F_w (slope unknown: taken as level).
  const double tau_x = p.mass * (accel_x - m.v * m.r) - (o.drag_x + rolling_x + caster_fx);
  // tau_y (eq. 9: the sum of all four tires' lateral forces) for a steady turn: only drag
  // besides the tires; eq. 24 then takes the casters' share out of it.
  const double tau_y = p.mass * (m.u * m.r) - o.drag_y;
  const double tau_yaw = p.yaw_inertia * accel_yaw - resist_moment - aligning;

  // Eq. 23-24 with the b/2 lever arm: F_y2 = kappa_2 F_y1; casters' F_y3, F_y4 as disturbance.
  const double kappa = options_.lateral_force_ratio;
  const double fy1 = (tau_y - caster_fy3 - caster_fy4) / (1.0 + kappa);
  const double moment_for_traction =
      tau_yaw - (1.0 + kappa) * p.axle_offset * fy1 -
      (caster_fy3 * p.front_caster_distance - caster_fy4 * p.rear_caster_distance);
  double fx[2] = {0.5 * tau_x + moment_for_traction / p.track, 0.5 * tau_x - moment_for_traction / p.track};

  // Traction limit of each wheel: the friction ellipse leaves D_x sqrt(1 - (F_y0/D_y)^2) for
  // traction at the current slip angle. Scaling both wheels by one factor keeps the ratio of
  // speed to turning demand.
  double scale[2], available[2];
  double cut = 1.0;
  for (int i = 0; i < 2; ++i) {
    scale[i] = vehicle::load_friction_scale(p, mu_, o.wheels[i].fz);
    const double peak_y = scale[i] * p.lateral.D;
    const double fy0 =
        scale[i] * vehicle::magic_formula(p.lateral, o.wheels[i].slip_angle * vehicle::kDegreesPerRadian);
    const double lateral_use = peak_y > 0.0 ? std::min(1.0, std::abs(fy0) / peak_y) : 1.0;
    available[i] = kTractionMargin * scale[i] * p.longitudinal.D * std::sqrt(1.0 - lateral_use * lateral_use);
    if (std::abs(fx[i]) > available[i]) cut = std::min(cut, available[i] / std::abs(fx[i]));
  }
  saturated_ = cut < 1.0;
  if (saturated_) {
    fx[0] *= cut;
    fx[1] *= cut;
  }

  // Inverse magic formula (monotone branch) -> slip ratio -> wheel surface speed (eq. 4).
  double omega_target[2], slip[2];
  const double omega_now[2] = {m.omega_right, m.omega_left};
  for (int i = 0; i < 2; ++i) {
    const double contact_vx = m.u - m.r * wheel_y[i];
    slip[i] = 0.0;
    if (scale[i] > 1e-9)
      slip[i] = vehicle::inverse_magic_formula(p.longitudinal, fx[i] / scale[i]) / vehicle::kPercent;
    omega_target[i] =
        vehicle::surface_speed_for_slip(slip[i], contact_vx, p.slip_velocity_floor) / p.wheel_radius;
  }

  // The wheel servo is first order (T_s): command the speed that reaches the target in the
  // lead time (the inverse of its step response), within the wheel-speed limit.
  const double decay = servo_decay_;
  vehicle::Input input;
  double* out[2] = {&input.omega_right, &input.omega_left};
  for (int i = 0; i < 2; ++i) {
    const double command_speed = (omega_target[i] - decay * omega_now[i]) / (1.0 - decay);
    *out[i] = std::clamp(command_speed, -kWheelSpeedLimit, kWheelSpeedLimit);
  }
  if (!std::isfinite(input.omega_right) || !std::isfinite(input.omega_left)) {
    ++faults_;
    return last_;
  }
  last_ = input;
  diagnostics_ = {mu_, accel_x, accel_yaw, tau_x,        tau_yaw,        fx[0],     fx[1],
                  fy1, slip[0], slip[1],   along_error_, heading_error_, saturated_};
  return input;
}

}  // namespace fuzzynav::control
