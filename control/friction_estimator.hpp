// SPDX-License-Identifier: GPL-3.0-or-later
// Online estimate of the tire-floor friction coefficient from what the robot measures (the
// paper's assumption iv): wheel speeds (encoders), body velocities and their change
// (localisation). See docs/control.md, "Friction estimator".
#pragma once

#include "control/controller.hpp"
#include "vehicle/params.hpp"

namespace fuzzynav::control {

// In the model every tire force is proportional to mu (D scales with mu; the friction-ellipse
// factor does not depend on it), so with the measured slips the model gives the tire forces
// per unit mu, phi, and the measured accelerations give the tire forces, z = mu * phi + noise.
// A least-squares fit with exponential forgetting (time constant `time_constant`) estimates
// mu; samples with little excitation (|phi| small: free rolling) change nothing, so the
// estimate holds its last value. Samples carry no friction information, and are skipped,
// while the body rests (static friction: a held robot's tires carry any force below the
// limit, whatever their slip), while the bumper reports a contact, and for kContactHoldOff
// after one (the wall's force is not a tire force).
class FrictionEstimator {
 public:
  FrictionEstimator(const vehicle::Params& params, double initial_mu, double time_constant);

  void reset(const Measurement& measurement, double mu);
  // Uses the change since the previous measurement; dt is the time between them.
  void update(const Measurement& measurement, double dt);
  double mu() const { return mu_; }
  long rejected_samples() const { return rejected_; }

  static constexpr double kContactHoldOff = 0.1;  // s
  static constexpr double kRestSpeed = 0.05;      // m/s: below this (body and wheels' sweep) it rests

 private:
  vehicle::Params params_;  // the controller's own copy of the plant model
  double time_constant_;
  double mu_;
  double prior_;
  Measurement previous_{};
  bool has_previous_ = false;
  double sum_phi_phi_ = 0.0;
  double sum_phi_z_ = 0.0;
  long rejected_ = 0;
  double last_contact_time_ = -1e300;
};

}  // namespace fuzzynav::control
