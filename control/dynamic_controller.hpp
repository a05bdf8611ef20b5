// SPDX-License-Identifier: GPL-3.0-or-later
// Integrated (dynamic) control, Sec. 4: computed torque (eq. 21-22) on a reference that cannot
// wind up, force allocation (eq. 23-24, b/2 lever arm), the inverse magic formula on its
// monotone branch and the wheel speeds from the slip ratio (eq. 4). docs/control.md.
#pragma once

#include "control/controller.hpp"
#include "control/friction_estimator.hpp"
#include "control/gains.hpp"

namespace fuzzynav::control {

// What the last update decided (for tests and traces).
struct DynamicDiagnostics {
  double mu = 0.0;                           // friction used by the inverse tire model
  double accel_x = 0.0;                      // commanded body-x acceleration, m/s^2 (eq. 21's q-hat)
  double accel_yaw = 0.0;                    // commanded yaw acceleration, rad/s^2
  double tau_x = 0.0, tau_yaw = 0.0;         // required traction force and yaw moment (eq. 22)
  double fx_right = 0.0, fx_left = 0.0;      // allocated traction (eq. 24)
  double fy_right = 0.0;                     // F_y1 of eq. 23-24 (lateral demand, not actuated)
  double slip_right = 0.0, slip_left = 0.0;  // from the inverse magic formula
  double along_error = 0.0;                  // pose error along the body x axis, m
  double heading_error = 0.0;                // rad
  bool saturated = false;                    // the traction limit cut the allocation
};

class DynamicController final : public Controller {
 public:
  DynamicController(const vehicle::Params& params, const ControllerOptions& options);
  std::string_view name() const override { return "dynamic"; }
  void reset(const Measurement& measurement) override;
  vehicle::Input update(const Measurement& measurement, const NavigationCommand& command, double dt) override;
  double mu_estimate() const override { return mu_; }
  long numeric_faults() const override { return faults_; }
  const DynamicDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  vehicle::Params params_;  // the controller's own copy of the plant model
  ControllerOptions options_;
  PdGains gains_;
  FrictionEstimator estimator_;
  double mu_;
  double servo_decay_;          // exp(-lead time / servo time constant)
  double along_error_ = 0.0;    // integral of the speed error: the pose error along x
  double heading_error_ = 0.0;  // integral of the yaw-rate error: the heading error
  bool saturated_ = false;
  vehicle::Input last_{};
  long faults_ = 0;
  DynamicDiagnostics diagnostics_{};
};

}  // namespace fuzzynav::control
