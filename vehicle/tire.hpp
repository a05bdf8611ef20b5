// SPDX-License-Identifier: GPL-3.0-or-later
// Tire kinematics and the magic formula (eq. 4, 5, 7, 19), shared by the plant and by the
// dynamic controller's inverse tire model. Units: see docs/model.md ("Tire coefficients").
#pragma once

#include "vehicle/params.hpp"

namespace fuzzynav::vehicle {

// Eq. 19: D sin(C atan(B u - E (B u - atan(B u)))).
double magic_formula(const MagicFormula& mf, double input);

// The largest input of the monotone branch (the peak of the curve) and the peak value, for
// C > 1; for C <= 1 the curve has no peak and is monotone: +infinity and its asymptote.
double magic_formula_peak_input(const MagicFormula& mf);

// Inverse of eq. 19 on its monotone branch [0, peak input], odd in `value`; |value| at or above
// the peak gives the peak input (saturation at the traction limit).
double inverse_magic_formula(const MagicFormula& mf, double value);

// Regularised slip ratio (eq. 4 with the sign flipped so that traction is positive):
// (r omega - v_x) / max(|r omega|, |v_x|, floor). Bounded in [-2, 2], finite at standstill.
double slip_ratio(double wheel_surface_speed, double contact_velocity_x, double floor);

// The wheel surface speed r*omega that gives slip ratio `slip` at contact velocity v_x
// (inverse of slip_ratio for |slip| < 1).
double surface_speed_for_slip(double slip, double contact_velocity_x, double floor);

// Slip angle (eq. 5 and 7, alpha = -zeta): -atan(v_y / max(|v_x|, floor)), in rad.
double slip_angle(double contact_velocity_x, double contact_velocity_y, double floor);

// Peak scaling of eq. 19's D with the floor's friction and the wheel's load.
inline double load_friction_scale(const Params& p, double mu, double fz) {
  return (mu / p.nominal_friction) * (fz / p.nominal_load);
}

// A smooth (C1) saturation: x (3 - x^2) / 2 on [-1, 1], sign(x) outside. Used for rolling
// resistance near standstill so it never pushes and never chatters.
double smooth_sign(double x);

inline constexpr double kPercent = 100.0;
inline constexpr double kDegreesPerRadian = 57.29577951308232;

}  // namespace fuzzynav::vehicle
