// SPDX-License-Identifier: GPL-3.0-or-later
// (Public because operators.hpp uses it; the names stay in namespace detail.)
// fuzzylite 6 compares floating-point values with a tolerance (`fuzzylite::macheps`, 1e-6 by
// default): two values are "equal" when they are identical, closer than 1e-6, or both NaN.
// Its terms, hedges, norms, activation methods and defuzzifiers branch on these comparisons,
// so the engine must use the same ones to give the same results (e.g. a Triangle is exactly 1
// within 1e-6 of its peak, and a rule whose degree is below 1e-6 does not fire).
// Facts from fuzzylite's documented Operation API (fl/Operation.h); see docs/engine.md.
#pragma once

#include <cmath>

namespace fuzzynav::fuzzy::detail {

inline constexpr double kMachEps = 1e-6;

inline bool is_nan(double x) noexcept { return x != x; }
inline bool is_finite(double x) noexcept { return std::isfinite(x); }
inline bool fl_eq(double a, double b) noexcept {
  return a == b || std::fabs(a - b) < kMachEps || (is_nan(a) && is_nan(b));
}
inline bool fl_lt(double a, double b) noexcept { return !fl_eq(a, b) && a < b; }
inline bool fl_gt(double a, double b) noexcept { return !fl_eq(a, b) && a > b; }
inline bool fl_le(double a, double b) noexcept { return fl_eq(a, b) || a < b; }
inline bool fl_ge(double a, double b) noexcept { return fl_eq(a, b) || a > b; }

// fuzzylite's min/max ignore a NaN operand (they return the other one). Written so that the
// compiler emits a branch-free minsd/maxsd plus one NaN blend: `a < b ? a : b` already
// returns b when a is NaN; only a NaN b needs the fix-up.
inline double fl_min(double a, double b) noexcept {
  const double m = a < b ? a : b;
  return is_nan(b) ? a : m;
}
inline double fl_max(double a, double b) noexcept {
  const double m = a > b ? a : b;
  return is_nan(b) ? a : m;
}
// fl_gt(degree, 0.0) for a rule's activation degree: above 0 by at least 1e-6 (NaN: false).
inline bool fires(double degree) noexcept { return degree >= kMachEps; }
// Clamping into a range uses exact comparisons; a NaN stays NaN.
inline double fl_bound(double x, double minimum, double maximum) noexcept {
  if (x > maximum) return maximum;
  if (x < minimum) return minimum;
  return x;
}

}  // namespace fuzzynav::fuzzy::detail
