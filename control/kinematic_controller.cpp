// SPDX-License-Identifier: GPL-3.0-or-later
#include "control/kinematic_controller.hpp"

#include <cmath>

namespace fuzzynav::control {

vehicle::Input kinematic_wheel_speeds(const vehicle::Params& p, const NavigationCommand& c) {
  const double half_track = 0.5 * p.track;
  return {(c.speed + c.yaw_rate * half_track) / p.wheel_radius,
          (c.speed - c.yaw_rate * half_track) / p.wheel_radius};
}

KinematicController::KinematicController(const vehicle::Params& params, const ControllerOptions& options)
    : params_(params),
      options_(options),
      estimator_(params, options.initial_mu, options.estimator_time_constant) {}

void KinematicController::reset(const Measurement& m) {
  estimator_.reset(m, options_.initial_mu);
  last_ = {};
}

vehicle::Input KinematicController::update(const Measurement& m, const NavigationCommand& c, double dt) {
  if (!std::isfinite(c.speed) || !std::isfinite(c.yaw_rate)) {
    ++faults_;
    return last_;
  }
  estimator_.update(m, dt);
  last_ = kinematic_wheel_speeds(params_, c);
  return last_;
}

}  // namespace fuzzynav::control
