// SPDX-License-Identifier: GPL-3.0-or-later
// The identities every T-norm, S-norm and hedge satisfies, and fuzzylite's documented
// special cases (its 1e-6 tolerance, its NaN-ignoring min and max).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "fuzzy_engine/names.hpp"
#include "fuzzy_engine/operators.hpp"

namespace fz = fuzzynav::fuzzy;

namespace {
const double kGrid[] = {0.0, 0.1, 0.25, 0.5, 0.7, 0.9, 1.0};
// The algebraic forms round, and HamacherSum's (a + b - 2ab) / (1 - ab) cancels near 1
// (at a = 0.9, b = 1 it is 1 - 1.1e-15); 1e-14 absorbs that, far below any meaningful error.
constexpr double kEps = 1e-14;
bool near(double a, double b) { return std::fabs(a - b) <= kEps; }
}  // namespace

TEST_CASE("every T-norm: identity 1, absorbing 0, commutative, monotone, below min", "[norms]") {
  for (const auto& [name, norm] : fz::tnorm_names()) {
    INFO(name);
    for (double a : kGrid) {
      CHECK(near(fz::tnorm(norm, a, 1.0), a));
      CHECK(fz::tnorm(norm, a, 0.0) == 0.0);
      for (double b : kGrid) {
        CHECK(fz::tnorm(norm, a, b) == fz::tnorm(norm, b, a));
        CHECK(fz::tnorm(norm, a, b) <= std::min(a, b) + kEps);
        if (b < 1.0) CHECK(fz::tnorm(norm, a, b) <= fz::tnorm(norm, a, 1.0) + kEps);
      }
    }
  }
}

TEST_CASE("every S-norm: identity 0, commutative, above max, absorbing 1 except UnboundedSum", "[norms]") {
  for (const auto& [name, norm] : fz::snorm_names()) {
    INFO(name);
    for (double a : kGrid) {
      CHECK(near(fz::snorm(norm, a, 0.0), a));
      if (norm != fz::SNorm::UnboundedSum) CHECK(near(fz::snorm(norm, a, 1.0), 1.0));
      for (double b : kGrid) {
        CHECK(fz::snorm(norm, a, b) == fz::snorm(norm, b, a));
        CHECK(fz::snorm(norm, a, b) >= std::max(a, b) - kEps);
      }
    }
  }
  CHECK(fz::snorm(fz::SNorm::UnboundedSum, 0.7, 0.9) == 0.7 + 0.9);
}

TEST_CASE("norm values at interior points match their formulas", "[norms]") {
  const double a = 0.5, b = 0.25;
  CHECK(fz::tnorm(fz::TNorm::Minimum, a, b) == 0.25);
  CHECK(fz::tnorm(fz::TNorm::AlgebraicProduct, a, b) == 0.125);
  CHECK(fz::tnorm(fz::TNorm::BoundedDifference, a, b) == 0.0);
  CHECK(fz::tnorm(fz::TNorm::BoundedDifference, 0.75, 0.5) == 0.25);
  CHECK(fz::tnorm(fz::TNorm::DrasticProduct, a, b) == 0.0);
  CHECK(near(fz::tnorm(fz::TNorm::EinsteinProduct, a, b), 0.125 / (2.0 - 0.625)));
  CHECK(near(fz::tnorm(fz::TNorm::HamacherProduct, a, b), 0.125 / 0.625));
  CHECK(fz::tnorm(fz::TNorm::NilpotentMinimum, a, b) == 0.0);
  CHECK(fz::tnorm(fz::TNorm::NilpotentMinimum, 0.75, 0.5) == 0.5);
  CHECK(fz::snorm(fz::SNorm::AlgebraicSum, a, b) == 0.625);
  CHECK(fz::snorm(fz::SNorm::BoundedSum, 0.75, 0.5) == 1.0);
  CHECK(fz::snorm(fz::SNorm::DrasticSum, a, b) == 1.0);
  CHECK(near(fz::snorm(fz::SNorm::EinsteinSum, a, b), 0.75 / 1.125));
  CHECK(near(fz::snorm(fz::SNorm::HamacherSum, a, b), (0.75 - 0.25) / (1.0 - 0.125)));
  CHECK(fz::snorm(fz::SNorm::NilpotentMaximum, a, b) == 0.5);
  CHECK(fz::snorm(fz::SNorm::NilpotentMaximum, 0.75, 0.5) == 1.0);
  CHECK(fz::snorm(fz::SNorm::NormalizedSum, 0.75, 0.5) == 1.0);  // (a+b)/max(1, a+b)
  CHECK(fz::snorm(fz::SNorm::NormalizedSum, a, b) == 0.75);
}

TEST_CASE("fuzzylite's special cases: 0/0 guards, 1e-6 tolerance, NaN-ignoring min/max", "[norms]") {
  CHECK(fz::tnorm(fz::TNorm::HamacherProduct, 0.0, 0.0) == 0.0);
  CHECK(fz::tnorm(fz::TNorm::HamacherProduct, 1e-7, 1e-7) == 0.0);  // a + b within 1e-6 of 0
  CHECK(fz::snorm(fz::SNorm::HamacherSum, 1.0, 1.0) == 1.0);
  CHECK(fz::tnorm(fz::TNorm::DrasticProduct, 1.0 - 5e-7, 0.3) == 0.3);  // max "equals" 1
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(fz::tnorm(fz::TNorm::Minimum, nan, 0.3) == 0.3);
  CHECK(fz::snorm(fz::SNorm::Maximum, 0.3, nan) == 0.3);
  CHECK(std::isnan(fz::tnorm(fz::TNorm::AlgebraicProduct, nan, 0.3)));
}

TEST_CASE("hedges: not, very, somewhat, extremely, seldom, any", "[hedges]") {
  for (double x : kGrid) {
    CHECK(near(fz::hedge(fz::Hedge::Not, fz::hedge(fz::Hedge::Not, x)), x));
    CHECK(fz::hedge(fz::Hedge::Very, x) == x * x);
    CHECK(near(std::pow(fz::hedge(fz::Hedge::Somewhat, x), 2.0), x));
    CHECK(fz::hedge(fz::Hedge::Any, x) == 1.0);
    // extremely and seldom are inverse S-curves through (0.5, 0.5), fixing 0 and 1.
    CHECK(near(fz::hedge(fz::Hedge::Seldom, fz::hedge(fz::Hedge::Extremely, x)), x));
  }
  CHECK(fz::hedge(fz::Hedge::Extremely, 0.5) == 0.5);
  CHECK(fz::hedge(fz::Hedge::Extremely, 0.25) == 0.125);
  CHECK(fz::hedge(fz::Hedge::Extremely, 0.75) == 0.875);
  CHECK(fz::hedge(fz::Hedge::Seldom, 0.5) == 0.5);
  CHECK(fz::hedge(fz::Hedge::Seldom, 0.125) == 0.25);
  CHECK(fz::hedge(fz::Hedge::Any, std::numeric_limits<double>::quiet_NaN()) == 1.0);
}
