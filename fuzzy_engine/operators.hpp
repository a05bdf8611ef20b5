// SPDX-License-Identifier: GPL-3.0-or-later
// T-norms, S-norms and hedges with fuzzylite 6's exact semantics (including its 1e-6 tolerance
// in the case distinctions and its NaN-ignoring min/max). Inline: the engine's hot loop uses
// them. Formulas: fuzzylite 6 documentation (fl/norm/*, fl/hedge/*), checked value by value
// against the installed library (tests/fuzzy_engine/test_operators.cpp); docs/engine.md notes
// where they differ from the textbook definitions.
#pragma once

#include <cmath>

#include "fuzzy_engine/fl_compare.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy {

inline double tnorm(TNorm norm, double a, double b) noexcept {
  using namespace detail;
  switch (norm) {
    case TNorm::Minimum:
      return fl_min(a, b);
    case TNorm::AlgebraicProduct:
      return a * b;
    case TNorm::BoundedDifference:
      return fl_max(0.0, a + b - 1.0);
    case TNorm::DrasticProduct:
      return fl_eq(fl_max(a, b), 1.0) ? fl_min(a, b) : 0.0;
    case TNorm::EinsteinProduct:
      return (a * b) / (2.0 - (a + b - a * b));
    // 0 when a + b is within 1e-6 of 0 (the formula's 0/0).
    case TNorm::HamacherProduct:
      return fl_eq(a + b, 0.0) ? 0.0 : (a * b) / (a + b - a * b);
    case TNorm::NilpotentMinimum:
      return fl_gt(a + b, 1.0) ? fl_min(a, b) : 0.0;
  }
  return std::nan("");
}

inline double snorm(SNorm norm, double a, double b) noexcept {
  using namespace detail;
  switch (norm) {
    case SNorm::Maximum:
      return fl_max(a, b);
    case SNorm::AlgebraicSum:
      return a + b - a * b;
    case SNorm::BoundedSum:
      return fl_min(1.0, a + b);
    case SNorm::DrasticSum:
      return fl_eq(fl_min(a, b), 0.0) ? fl_max(a, b) : 1.0;
    case SNorm::EinsteinSum:
      return (a + b) / (1.0 + a * b);
    // 1 when a * b is within 1e-6 of 1 (the formula's 0/0).
    case SNorm::HamacherSum:
      return fl_eq(a * b, 1.0) ? 1.0 : (a + b - 2.0 * a * b) / (1.0 - a * b);
    case SNorm::NilpotentMaximum:
      return fl_lt(a + b, 1.0) ? fl_max(a, b) : 1.0;
    case SNorm::NormalizedSum:
      return (a + b) / fl_max(1.0, a + b);
    case SNorm::UnboundedSum:
      return a + b;
  }
  return std::nan("");
}

// A hedge applied to a membership degree. `Any` gives 1 whatever the degree.
inline double hedge(Hedge hedge, double x) noexcept {
  using namespace detail;
  switch (hedge) {
    case Hedge::Not:
      return 1.0 - x;
    case Hedge::Very:
      return x * x;
    case Hedge::Somewhat:
      return std::sqrt(x);
    case Hedge::Extremely:
      return fl_le(x, 0.5) ? 2.0 * x * x : 1.0 - 2.0 * (1.0 - x) * (1.0 - x);
    case Hedge::Seldom:
      return fl_le(x, 0.5) ? std::sqrt(0.5 * x) : 1.0 - std::sqrt(0.5 * (1.0 - x));
    case Hedge::Any:
      return 1.0;
  }
  return std::nan("");
}

}  // namespace fuzzynav::fuzzy
