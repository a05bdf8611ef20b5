// SPDX-License-Identifier: GPL-3.0-or-later
// The RobuLab-10 plant: state, input, ground, and the fixed-step integrator (Sec. 2, eq. 1-20).
// Conventions (REP-103): world X, Y on the floor, Z up; body x forward, y left; yaw
// counter-clockwise positive. Index 0 is the right wheel (paper's wheel 1), 1 the left
// (wheel 2). This header is Eigen-free; vehicle/dynamics.hpp has the Eigen-typed derivatives.
#pragma once

#include <array>

#include "vehicle/params.hpp"

namespace fuzzynav::vehicle {

inline constexpr int kRight = 0;
inline constexpr int kLeft = 1;
inline constexpr int kFront = 0;  // caster index
inline constexpr int kRear = 1;

struct State {
  double x = 0.0;            // X of the mass centre, m (world)
  double y = 0.0;            // Y of the mass centre, m (world)
  double yaw = 0.0;          // epsilon, rad (continuous, not wrapped)
  double u = 0.0;            // body-frame forward velocity, m/s
  double v = 0.0;            // body-frame lateral velocity (positive left), m/s
  double r = 0.0;            // yaw rate, rad/s
  double omega_right = 0.0;  // wheel speeds, rad/s (positive rolls the robot forward)
  double omega_left = 0.0;
  double caster_front = 0.0;  // caster headings relative to body x, rad (wrapped to [-pi, pi))
  double caster_rear = 0.0;
};
inline constexpr int kStateSize = 10;

// What the wheel servos are told: commanded wheel speeds, rad/s.
struct Input {
  double omega_right = 0.0;
  double omega_left = 0.0;
};

// The floor under the robot. The slopes are the floor plane's inclination along world X and Y
// (rad, positive = the floor rises along +X / +Y); the model turns them into the body-frame
// gamma_x, gamma_y of eq. 13 with the yaw.
struct Ground {
  double mu = 0.75;                  // tire-floor friction coefficient
  double rolling_resistance = 0.02;  // f_r of every wheel on this floor
  double slope_x = 0.0;
  double slope_y = 0.0;
};

// Level ground with the vehicle's nominal friction and rolling resistance.
Ground nominal_ground(const Params& params);

// A floor tilted by `slope` (rad, steepest inclination) rising towards the world azimuth
// `uphill_direction` (rad), as sim::Ground describes it: slope_x = asin(sin(slope) cos(dir)),
// slope_y = asin(sin(slope) sin(dir)). With these the model's body-frame gamma_x is exactly
// asin(sin(slope) cos(yaw - dir)) for a heading measured in the floor plane.
Ground tilted_plane(double mu, double rolling_resistance, double slope, double uphill_direction);

// Per-wheel tire quantities (for traces and the controller's tests).
struct WheelQuantities {
  double slip_ratio = 0.0;       // fraction, positive = traction (docs/model.md, eq. 4)
  double slip_angle = 0.0;       // rad, alpha = -zeta (eq. 5, 7)
  double fx = 0.0;               // longitudinal tire force on the robot, N (body x)
  double fy = 0.0;               // lateral tire force, N (body y)
  double fz = 0.0;               // vertical load, N
  double aligning_torque = 0.0;  // M_alpha about z, N m
  double rolling_force = 0.0;    // rolling resistance on the robot, N (body x)
  double motor_torque = 0.0;     // servo output, N m
  bool torque_saturated = false;
};

struct CasterQuantities {
  double fz = 0.0;       // N
  double force_x = 0.0;  // rolling resistance on the robot, body frame, N
  double force_y = 0.0;  // its lateral part while the caster is misaligned, N
};

struct Outputs {
  std::array<WheelQuantities, 2> wheels{};
  std::array<CasterQuantities, 2> casters{};
  double drag_x = 0.0, drag_y = 0.0;        // N, body frame
  double gravity_x = 0.0, gravity_y = 0.0;  // N, body frame
  double force_x = 0.0, force_y = 0.0;      // total external force, body frame, N
  double moment_z = 0.0;                    // total yaw moment about the mass centre, N m
  double u_dot = 0.0, v_dot = 0.0, r_dot = 0.0;
};

// The model's forces and accelerations at one state (the same code derivatives() runs).
Outputs evaluate(const Params& params, const State& state, const Input& input, const Ground& ground);

enum class StepStatus { ok, non_finite };

// Advances `state` by one fixed step. Allocates nothing and throws nothing. If the result (or an
// input) is not finite, `state` is left as it was and non_finite is returned: callers count
// these numeric faults instead of throwing from the hot loop.
StepStatus step(const Params& params, State& state, const Input& input, const Ground& ground, double dt,
                Integrator integrator);
inline StepStatus step(const Params& params, State& state, const Input& input, const Ground& ground) {
  return step(params, state, input, ground, params.time_step, params.integrator);
}

bool is_finite(const State& state);

// Physical bounds of a wheeled robot's state (docs/model.md, "Plausible values"): beyond them
// the integration has run away although every number is still finite (a run that reported
// 4.3e217 m of path). 100 m/s forward or sideways, 100 rad/s of yaw rate, 200 m/s at a wheel's
// rim.
inline constexpr double kMaxPlausibleSpeed = 100.0;     // m/s
inline constexpr double kMaxPlausibleYawRate = 100.0;   // rad/s
inline constexpr double kMaxPlausibleRimSpeed = 200.0;  // m/s
// The first state variable beyond its bound ("u", "v", "r", "omega_right", "omega_left"), or
// nullptr when the state is within them.
const char* beyond_physical_bounds(const Params& params, const State& state);

// Kinetic energy of the body and the wheels (the casters are massless), J.
double kinetic_energy(const Params& params, const State& state);
// Potential energy on the ground's plane relative to the origin, J.
double potential_energy(const Params& params, const State& state, const Ground& ground);

// Body-frame velocity of a body point given in the body frame.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};
Vec2 body_point_velocity(const State& state, Vec2 body_point);

// The footprint rectangle's corners in world coordinates: front-right, front-left, rear-left,
// rear-right.
std::array<Vec2, 4> footprint_corners(const Params& params, const State& state);

}  // namespace fuzzynav::vehicle
