// SPDX-License-Identifier: GPL-3.0-or-later
// The low-level controllers of Sec. 4: they turn the navigator's `speed` and `yawrate` into
// commanded wheel speeds. Two implementations, chosen by name: "kinematic" (inverse of eq. 2,
// slip ignored) and "dynamic" (computed torque eq. 21-22, allocation eq. 23-24, inverse magic
// formula, eq. 4). See docs/control.md.
//
// The closed loop calls update() every kControlPeriod (5 ms, i.e. every 5th physics step at the
// default 1 ms) and holds the returned wheel speeds in between. update() allocates nothing and
// throws nothing; numeric trouble is counted (numeric_faults()) and answered with a safe input.
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <string_view>

#include "vehicle/model.hpp"

namespace fuzzynav::control {

inline constexpr double kControlPeriod = 0.005;  // s

// What the navigator asks for (its two outputs).
struct NavigationCommand {
  double speed = 0.0;     // m/s, body-frame forward speed
  double yaw_rate = 0.0;  // rad/s, counter-clockwise positive
};

// What the robot measures: pose and body velocities from localisation (assumption iii),
// wheel speeds from the encoders. No friction, no slope, no tire force.
struct Measurement {
  double time = 0.0;  // s
  double x = 0.0, y = 0.0, yaw = 0.0;
  double u = 0.0, v = 0.0, r = 0.0;
  double omega_right = 0.0, omega_left = 0.0;
  // Ground truth of the floor's mu, read only when ControllerOptions::friction is
  // FrictionSource::ground_truth (the ablation); NaN otherwise is fine.
  double true_mu = std::numeric_limits<double>::quiet_NaN();
  // The bumper: true while the body touches an obstacle. The friction estimator ignores such
  // samples (a wall's force is not a tire force). Default false.
  bool in_contact = false;
};

// The measurement a perfect localisation and perfect encoders give for a plant state.
Measurement measure(const vehicle::State& state, double time,
                    double true_mu = std::numeric_limits<double>::quiet_NaN(), bool in_contact = false);

enum class FrictionSource {
  estimated,     // FrictionEstimator, from measurable quantities (the paper's assumption iv)
  ground_truth,  // Measurement::true_mu (ablation)
};

struct ControllerOptions {
  FrictionSource friction = FrictionSource::estimated;
  double initial_mu = 0.75;              // the estimator's prior until the tires are excited
  double pd_frequency_hz = 3.0;          // Appendix: f_PD = 3 Hz
  double pd_damping = 1.0;               // Appendix: zeta_PD = 1
  double lateral_force_ratio = 1.0;      // kappa_2 of eq. 23 (F_y2 = kappa_2 F_y1)
  double speed_band = 0.02;              // m/s: beyond this speed error the pose reference re-anchors
  double yaw_rate_band = 0.02;           // rad/s: the same for the yaw rate
  double servo_lead_time = 0.01;         // s: the wheel-speed command reaches its target in this time
  double estimator_time_constant = 0.5;  // s, forgetting of the friction estimator
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string_view name() const = 0;
  // Starts (or restarts) from the measured state; forgets the reference and the history.
  virtual void reset(const Measurement& measurement) = 0;
  // One control period: the wheel speeds to command until the next call. `dt` is the time since
  // the previous call (normally kControlPeriod).
  virtual vehicle::Input update(const Measurement& measurement, const NavigationCommand& command,
                                double dt) = 0;
  // The friction coefficient the controller currently believes in.
  virtual double mu_estimate() const = 0;
  // Updates that met a non-finite value and returned a safe (zero-speed or previous) command.
  virtual long numeric_faults() const = 0;
};

// "kinematic", "dynamic".
std::span<const std::string_view> controller_names();

// Throws std::invalid_argument naming the valid names for an unknown `name`.
std::unique_ptr<Controller> make_controller(std::string_view name, const vehicle::Params& params,
                                            const ControllerOptions& options = {});

}  // namespace fuzzynav::control
