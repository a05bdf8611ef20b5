// SPDX-License-Identifier: GPL-3.0-or-later
#include "control/friction_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "vehicle/model.hpp"

namespace fuzzynav::control {
namespace {
constexpr double kMinimumMu = 0.05;
constexpr double kMaximumMu = 1.5;
// Below this regressor size (tire force per unit mu, N) a sample carries no information.
constexpr double kExcitation = 2.0;
}  // namespace

FrictionEstimator::FrictionEstimator(const vehicle::Params& params, double initial_mu, double time_constant)
    : params_(params), time_constant_(time_constant), mu_(initial_mu), prior_(initial_mu) {}

void FrictionEstimator::reset(const Measurement& measurement, double mu) {
  mu_ = mu;
  prior_ = mu;
  previous_ = measurement;
  has_previous_ = true;
  sum_phi_phi_ = 0.0;
  sum_phi_z_ = 0.0;
}

void FrictionEstimator::update(const Measurement& m, double dt) {
  if (!has_previous_ || !(dt > 0.0)) {
    previous_ = m;
    has_previous_ = true;
    return;
  }
  if (m.in_contact) last_contact_time_ = m.time;
  if (m.in_contact || m.time - last_contact_time_ < kContactHoldOff) {
    previous_ = m;  // restart the differencing after the contact
    return;
  }
  const Measurement& p = previous_;
  // The mean acceleration over the interval belongs to the interval's midpoint state.
  vehicle::State mid;
  mid.u = 0.5 * (m.u + p.u);
  mid.v = 0.5 * (m.v + p.v);
  mid.r = 0.5 * (m.r + p.r);
  mid.omega_right = 0.5 * (m.omega_right + p.omega_right);
  mid.omega_left = 0.5 * (m.omega_left + p.omega_left);
  // Caster headings are not measured: assume them trailing their pivot's velocity.
  const double pivot_front_vy = mid.v + mid.r * params_.front_caster_distance;
  const double pivot_rear_vy = mid.v - mid.r * params_.rear_caster_distance;
  mid.caster_front = (mid.u == 0.0 && pivot_front_vy == 0.0) ? 0.0 : std::atan2(pivot_front_vy, mid.u);
  mid.caster_rear = (mid.u == 0.0 && pivot_rear_vy == 0.0) ? 0.0 : std::atan2(pivot_rear_vy, mid.u);
  const double a_u = (m.u - p.u) / dt;
  const double a_v = (m.v - p.v) / dt;
  const double a_r = (m.r - p.r) / dt;
  previous_ = m;
  const bool resting =
      std::hypot(mid.u, mid.v) < kRestSpeed && std::abs(mid.r) * 0.5 * params_.track < kRestSpeed;
  if (resting) return;
  if (!std::isfinite(a_u) || !std::isfinite(a_v) || !std::isfinite(a_r) || !vehicle::is_finite(mid)) {
    ++rejected_;
    return;
  }

  // The model at mu = 1 on a level floor (the slope is not measured: it biases the estimate).
  vehicle::Ground unit_ground{1.0, params_.rolling_resistance, 0.0, 0.0};
  const vehicle::Outputs o =
      vehicle::evaluate(params_, mid, vehicle::Input{mid.omega_right, mid.omega_left}, unit_ground);
  const double half_track = 0.5 * params_.track;
  const double wheel_y[2] = {-half_track, half_track};
  double phi_x = 0.0, phi_y = 0.0, rolling_x = 0.0, rolling_moment = 0.0;
  for (int i = 0; i < 2; ++i) {
    phi_x += o.wheels[i].fx;
    phi_y += o.wheels[i].fy;
    rolling_x += o.wheels[i].rolling_force;
    rolling_moment += -wheel_y[i] * o.wheels[i].rolling_force;
  }
  const double caster_x = o.casters[0].force_x + o.casters[1].force_x;
  const double caster_y = o.casters[0].force_y + o.casters[1].force_y;
  const double caster_moment = params_.front_caster_distance * o.casters[0].force_y -
                               params_.rear_caster_distance * o.casters[1].force_y;
  const double tire_moment = o.moment_z - rolling_moment - caster_moment;

  // Measured tire forces: Newton-Euler in the body frame minus the modelled resistances.
  const double z_x = params_.mass * (a_u - mid.v * mid.r) - (o.drag_x + rolling_x + caster_x);
  const double z_y = params_.mass * (a_v + mid.u * mid.r) - (o.drag_y + caster_y);
  const double z_r = (params_.yaw_inertia * a_r - rolling_moment - caster_moment) / half_track;
  const double phi_r = tire_moment / half_track;

  // An impact or a wall gives forces no tire can: such samples are not about friction.
  const double limit = 3.0 * params_.mass * params_.gravity;
  if (std::abs(z_x) > limit || std::abs(z_y) > limit || std::abs(z_r) > limit) {
    ++rejected_;
    return;
  }
  const double forget = std::exp(-dt / time_constant_);
  sum_phi_phi_ = forget * sum_phi_phi_ + phi_x * phi_x + phi_y * phi_y + phi_r * phi_r;
  sum_phi_z_ = forget * sum_phi_z_ + phi_x * z_x + phi_y * z_y + phi_r * z_r;
  // Enough information: the forgetting window holds the equivalent of kExcitation newtons.
  const double enough = kExcitation * kExcitation * (time_constant_ / dt);
  if (sum_phi_phi_ > enough) mu_ = std::clamp(sum_phi_z_ / sum_phi_phi_, kMinimumMu, kMaximumMu);
}

}  // namespace fuzzynav::control
