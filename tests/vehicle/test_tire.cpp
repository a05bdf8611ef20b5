// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "vehicle/tire.hpp"

using namespace fuzzynav::vehicle;

TEST_CASE("Table A1's coefficients peak near 14 % slip and 14 degrees of slip angle", "[tire]") {
  const Params p = table_a1();
  // Independent: with E ~ 0, the peak is where C atan(B u) = pi/2, i.e. u = tan(pi / (2C)) / B.
  const double expected_x = std::tan(std::numbers::pi / (2.0 * p.longitudinal.C)) / p.longitudinal.B;
  const double expected_y = std::tan(std::numbers::pi / (2.0 * p.lateral.C)) / p.lateral.B;
  // |E| ~ 1e-5 moves the peak by about |E| relatively: 1e-4 covers it.
  CHECK(magic_formula_peak_input(p.longitudinal) == Approx(expected_x).epsilon(1e-4));
  CHECK(magic_formula_peak_input(p.lateral) == Approx(expected_y).epsilon(1e-4));
  CHECK(expected_x == Approx(14.26).margin(0.01));  // percent (PAPER-NOTES: "near 14 %")
  CHECK(expected_y == Approx(14.00).margin(0.01));  // degrees
  // The curve's maximum, found by scanning, is D at that input.
  double best = 0.0, best_input = 0.0;
  for (double u = 0.0; u < 100.0; u += 0.001) {
    const double f = magic_formula(p.longitudinal, u);
    if (f > best) best = f, best_input = u;
  }
  CHECK(best == Approx(p.longitudinal.D).epsilon(1e-9));
  CHECK(best_input == Approx(expected_x).margin(0.002));  // the scan's step
}

TEST_CASE("the inverse magic formula undoes eq. 19 on the monotone branch and saturates", "[tire]") {
  const Params p = table_a1();
  for (double fraction : {-0.99, -0.5, -0.01, 0.0, 0.2, 0.7, 0.999}) {
    const double value = fraction * p.longitudinal.D;
    const double input = inverse_magic_formula(p.longitudinal, value);
    CHECK(magic_formula(p.longitudinal, input) == Approx(value).margin(1e-9));
    CHECK(std::abs(input) <= magic_formula_peak_input(p.longitudinal));
  }
  const double peak = magic_formula_peak_input(p.lateral);
  CHECK(inverse_magic_formula(p.lateral, 2.0 * p.lateral.D) == Approx(peak));
  CHECK(inverse_magic_formula(p.lateral, -2.0 * p.lateral.D) == Approx(-peak));
}

TEST_CASE("slip ratio: traction positive, bounded, finite at standstill", "[tire]") {
  const double floor = 0.2;
  CHECK(slip_ratio(1.0, 0.9, floor) == Approx(0.1));   // (r w - v) / (r w)
  CHECK(slip_ratio(0.9, 1.0, floor) == Approx(-0.1));  // braking: / v
  CHECK(slip_ratio(0.0, 0.0, floor) == 0.0);
  CHECK(slip_ratio(0.05, 0.0, floor) == Approx(0.25));  // the floor bounds it near standstill
  CHECK(slip_ratio(1.0, 0.0, floor) == 1.0);            // spinning at rest: 100 %
  CHECK(slip_ratio(0.0, 1.0, floor) == -1.0);           // locked wheel sliding
  CHECK(slip_ratio(-1.0, 1.0, floor) == -2.0);          // reversed against the motion
  for (double slip : {-0.9, -0.3, -0.01, 0.0, 0.05, 0.5, 0.9})
    for (double v : {-2.0, -0.1, 0.0, 0.05, 0.3, 2.0})
      CHECK(slip_ratio(surface_speed_for_slip(slip, v, floor), v, floor) == Approx(slip).margin(1e-12));
}

TEST_CASE("slip angle is minus the velocity angle and stays finite at rest", "[tire]") {
  const double floor = 0.2;
  CHECK(slip_angle(1.0, 0.1, floor) == Approx(-std::atan(0.1)));
  CHECK(slip_angle(-1.0, 0.1, floor) == Approx(-std::atan(0.1)));  // reversing: force still opposes v_y
  CHECK(slip_angle(0.0, 0.0, floor) == 0.0);
  CHECK(slip_angle(0.0, 0.02, floor) == Approx(-std::atan(0.1)));
}

TEST_CASE("smooth_sign is C1 and saturates at +-1", "[tire]") {
  CHECK(smooth_sign(0.0) == 0.0);
  CHECK(smooth_sign(1.0) == 1.0);
  CHECK(smooth_sign(-3.0) == -1.0);
  CHECK(smooth_sign(0.5) == Approx(0.6875));
  // derivative continuous at 1: one-sided slopes agree to the finite-difference error
  const double h = 1e-6;
  CHECK((smooth_sign(1.0) - smooth_sign(1.0 - h)) / h == Approx(0.0).margin(1e-5));
}
