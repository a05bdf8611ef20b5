// SPDX-License-Identifier: GPL-3.0-or-later
#include "vehicle/tire.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace fuzzynav::vehicle {
namespace {

// phi(x) = (1 - E) x + E atan(x): the argument of the outer atan of eq. 19 with x = B u.
double phi(double E, double x) { return (1.0 - E) * x + E * std::atan(x); }

// Solves phi(x) = target for x >= 0 (phi is increasing for E < 1).
double solve_phi(double E, double target) {
  double x = target;  // exact for E = 0, a good start for |E| << 1
  for (int i = 0; i < 30; ++i) {
    const double slope = (1.0 - E) + E / (1.0 + x * x);
    if (!(slope > 0.0)) break;
    const double step = (phi(E, x) - target) / slope;
    x -= step;
    if (x < 0.0) x = 0.0;
    if (std::abs(step) <= 1e-14 * (1.0 + std::abs(x))) break;
  }
  return x;
}

// atan by Abramowitz & Stegun, Handbook of Mathematical Functions, 4.4.49 (|error| <= 2e-8 on
// [0, 1]), extended by atan(x) = pi/2 - atan(1/x). Used only inside eq. 19's E term, where it
// is multiplied by E: for Table A1's |E| <= 7.5e-5 that is an error below 2e-12 in the
// argument of the outer atan, while saving one of eq. 19's three transcendental calls.
double atan_for_e_term(double x) {
  const double a = std::abs(x);
  const bool invert = a > 1.0;
  const double t = invert ? 1.0 / a : a;
  const double t2 = t * t;
  const double p =
      t * (0.9999993329 +
           t2 * (-0.3332985605 +
                 t2 * (0.1994653599 +
                       t2 * (-0.1390853351 +
                             t2 * (0.0964200441 +
                                   t2 * (-0.0559098861 + t2 * (0.0218612288 - 0.0040540580 * t2)))))));
  const double result = invert ? 0.5 * std::numbers::pi - p : p;
  return x < 0.0 ? -result : result;
}

// Below this |E| the E term uses atan_for_e_term (see there).
constexpr double kSmallE = 1e-3;

}  // namespace

double magic_formula(const MagicFormula& mf, double input) {
  const double bx = mf.B * input;
  const double inner = std::abs(mf.E) < kSmallE ? atan_for_e_term(bx) : std::atan(bx);
  return mf.D * std::sin(mf.C * std::atan(bx - mf.E * (bx - inner)));
}

double magic_formula_peak_input(const MagicFormula& mf) {
  if (mf.C <= 1.0) return std::numeric_limits<double>::infinity();
  const double target = std::tan(std::numbers::pi / (2.0 * mf.C));
  return solve_phi(mf.E, target) / mf.B;
}

double inverse_magic_formula(const MagicFormula& mf, double value) {
  const double magnitude = std::abs(value);
  const double peak_input = magic_formula_peak_input(mf);
  const double peak_value =
      std::isfinite(peak_input) ? std::abs(mf.D) : std::abs(mf.D * std::sin(mf.C * std::numbers::pi / 2.0));
  double input;
  if (!(magnitude < peak_value)) {
    input = std::isfinite(peak_input) ? peak_input : 1e6 / mf.B;
  } else {
    const double outer = std::asin(magnitude / std::abs(mf.D)) / mf.C;  // atan(phi) on the monotone branch
    input = solve_phi(mf.E, std::tan(outer)) / mf.B;
    if (std::isfinite(peak_input)) input = std::min(input, peak_input);
  }
  return value < 0.0 ? -input : input;
}

double slip_ratio(double wheel_surface_speed, double contact_velocity_x, double floor) {
  const double denominator = std::max({std::abs(wheel_surface_speed), std::abs(contact_velocity_x), floor});
  return (wheel_surface_speed - contact_velocity_x) / denominator;
}

double surface_speed_for_slip(double slip, double v, double floor) {
  // slip_ratio is increasing in the surface speed w for |slip| < 1, so exactly one of the three
  // denominators is consistent; try each and keep the one that reproduces `slip`.
  const double candidates[] = {
      v > 0.0 ? v / (1.0 - slip) : v / (1.0 + slip),  // denominator |w|
      v + slip * std::abs(v),                         // denominator |v|
      v + slip * floor,                               // denominator floor
  };
  double best = candidates[2];
  double best_error = std::numeric_limits<double>::infinity();
  for (double w : candidates) {
    if (!std::isfinite(w)) continue;
    const double error = std::abs(slip_ratio(w, v, floor) - slip);
    if (error < best_error) {
      best_error = error;
      best = w;
    }
  }
  return best;
}

double slip_angle(double contact_velocity_x, double contact_velocity_y, double floor) {
  return -std::atan(contact_velocity_y / std::max(std::abs(contact_velocity_x), floor));
}

double smooth_sign(double x) {
  if (x >= 1.0) return 1.0;
  if (x <= -1.0) return -1.0;
  return 0.5 * x * (3.0 - x * x);
}

}  // namespace fuzzynav::vehicle
