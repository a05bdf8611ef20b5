// SPDX-License-Identifier: GPL-3.0-or-later
// Kinematic control (Sec. 5, "differential steering"): the wheel speeds from the inverse of
// eq. 2, slip ignored.
#pragma once

#include "control/controller.hpp"
#include "control/friction_estimator.hpp"

namespace fuzzynav::control {

// Inverse of eq. 2 in REP-103 (yaw counter-clockwise, right wheel faster turns left):
// omega_right = (V + r b/2) / r_t, omega_left = (V - r b/2) / r_t.
vehicle::Input kinematic_wheel_speeds(const vehicle::Params& params, const NavigationCommand& command);

class KinematicController final : public Controller {
 public:
  KinematicController(const vehicle::Params& params, const ControllerOptions& options);
  std::string_view name() const override { return "kinematic"; }
  void reset(const Measurement& measurement) override;
  vehicle::Input update(const Measurement& measurement, const NavigationCommand& command, double dt) override;
  // Estimated for the trace only: the kinematic law does not use it.
  double mu_estimate() const override { return estimator_.mu(); }
  long numeric_faults() const override { return faults_; }

 private:
  vehicle::Params params_;
  ControllerOptions options_;
  FrictionEstimator estimator_;
  vehicle::Input last_{};
  long faults_ = 0;
};

}  // namespace fuzzynav::control
