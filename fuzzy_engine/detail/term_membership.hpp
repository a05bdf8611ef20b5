// SPDX-License-Identifier: GPL-3.0-or-later
// Membership functions of the term types, one overload per value struct, with fuzzylite 6's
// semantics: a NaN input gives NaN (Constant and Linear excepted: they ignore x), case
// distinctions use fuzzylite's 1e-6 tolerance (fl_compare.hpp), and `height` scales the
// result. The shapes are the textbook ones named in fuzzylite's documentation; the branch
// structure was established by comparing against the installed library point by point
// (tests/fuzzy_engine/test_terms_vs_fuzzylite.cpp). Inline so that the engine's fuzzification
// loop can inline them.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>

#include "fuzzy_engine/fl_compare.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy::detail {

inline constexpr double kPi = 3.14159265358979323846;

inline double membership_of(const Bell& t, double x) noexcept {
  if (is_nan(x)) return x;
  return t.height * (1.0 / (1.0 + std::pow(std::fabs((x - t.center) / t.width), 2.0 * t.slope)));
}

inline double membership_of(const Binary& t, double x) noexcept {
  if (is_nan(x)) return x;
  if (t.direction > t.start && fl_ge(x, t.start)) return t.height * 1.0;
  if (t.direction < t.start && fl_le(x, t.start)) return t.height * 1.0;
  return t.height * 0.0;
}

inline double membership_of(const Concave& t, double x) noexcept {
  if (is_nan(x)) return x;
  if (fl_le(t.inflection, t.end)) {  // increasing towards `end`
    if (fl_lt(x, t.end)) return t.height * (t.end - t.inflection) / (2.0 * t.end - t.inflection - x);
  } else {  // decreasing towards `end`
    if (fl_gt(x, t.end)) return t.height * (t.inflection - t.end) / (t.inflection - 2.0 * t.end + x);
  }
  return t.height * 1.0;
}

inline double membership_of(const Constant& t, double) noexcept { return t.value; }

inline double membership_of(const Cosine& t, double x) noexcept {
  if (is_nan(x)) return x;
  if (fl_lt(x, t.center - 0.5 * t.width) || fl_gt(x, t.center + 0.5 * t.width)) return t.height * 0.0;
  return t.height * (0.5 * (1.0 + std::cos(2.0 / t.width * kPi * (x - t.center))));
}

inline double membership_of(const Discrete& t, double x) noexcept {
  if (is_nan(x)) return x;
  const auto& points = t.points;
  if (points.empty()) return std::nan("");
  if (points.size() == 1) return t.height * points.front().second;
  if (fl_le(x, points.front().first)) return t.height * points.front().second;
  if (fl_ge(x, points.back().first)) return t.height * points.back().second;
  // The first point whose abscissa is not below x (points are sorted by abscissa).
  const auto upper =
      std::lower_bound(points.begin(), points.end(), x,
                       [](const std::pair<double, double>& p, double v) { return p.first < v; });
  if (fl_eq(x, upper->first)) return t.height * upper->second;
  const auto lower = upper - 1;
  return t.height * ((upper->second - lower->second) / (upper->first - lower->first) * (x - lower->first) +
                     lower->second);
}

inline double membership_of(const Gaussian& t, double x) noexcept {
  if (is_nan(x)) return x;
  const double d = x - t.mean;
  return t.height * std::exp((-d * d) / (2.0 * t.standard_deviation * t.standard_deviation));
}

inline double membership_of(const GaussianProduct& t, double x) noexcept {
  if (is_nan(x)) return x;
  double a = 1.0, b = 1.0;
  if (fl_lt(x, t.mean_a)) {
    const double d = x - t.mean_a;
    a = std::exp((-d * d) / (2.0 * t.standard_deviation_a * t.standard_deviation_a));
  }
  if (fl_gt(x, t.mean_b)) {
    const double d = x - t.mean_b;
    b = std::exp((-d * d) / (2.0 * t.standard_deviation_b * t.standard_deviation_b));
  }
  return t.height * a * b;
}

// Linear: the weighted sum of the engine's input values (x is not used).
inline double membership_of(const Linear& t, std::span<const double> inputs) noexcept {
  double result = 0.0;
  const std::size_t n = inputs.size();
  for (std::size_t i = 0; i < n && i < t.coefficients.size(); ++i) result += t.coefficients[i] * inputs[i];
  if (t.coefficients.size() > n) result += t.coefficients.back();
  return result;
}

inline double s_shape(double x, double start, double end) noexcept {
  if (fl_le(x, start)) return 0.0;
  if (fl_le(x, 0.5 * (start + end))) {
    const double r = (x - start) / (end - start);
    return 2.0 * r * r;
  }
  if (fl_lt(x, end)) {
    const double r = (x - end) / (end - start);
    return 1.0 - 2.0 * r * r;
  }
  return 1.0;
}

inline double z_shape(double x, double start, double end) noexcept {
  if (fl_le(x, start)) return 1.0;
  if (fl_le(x, 0.5 * (start + end))) {
    const double r = (x - start) / (end - start);
    return 1.0 - 2.0 * r * r;
  }
  if (fl_lt(x, end)) {
    const double r = (x - end) / (end - start);
    return 2.0 * r * r;
  }
  return 0.0;
}

inline double membership_of(const PiShape& t, double x) noexcept {
  if (is_nan(x)) return x;
  return t.height * s_shape(x, t.bottom_left, t.top_left) * z_shape(x, t.top_right, t.bottom_right);
}

inline double membership_of(const Ramp& t, double x) noexcept {
  if (is_nan(x)) return x;
  if (fl_eq(t.start, t.end)) return t.height * 0.0;
  if (fl_lt(t.start, t.end)) {
    if (fl_le(x, t.start)) return t.height * 0.0;
    if (fl_ge(x, t.end)) return t.height * 1.0;
    return t.height * (x - t.start) / (t.end - t.start);
  }
  if (fl_ge(x, t.start)) return t.height * 0.0;
  if (fl_le(x, t.end)) return t.height * 1.0;
  return t.height * (t.start - x) / (t.start - t.end);
}

inline double membership_of(const Rectangle& t, double x) noexcept {
  if (is_nan(x)) return x;
  if (fl_ge(x, t.start) && fl_le(x, t.end)) return t.height * 1.0;
  return t.height * 0.0;
}

inline double membership_of(const Sigmoid& t, double x) noexcept {
  if (is_nan(x)) return x;
  return t.height * 1.0 / (1.0 + std::exp(-t.slope * (x - t.inflection)));
}

inline double membership_of(const SigmoidDifference& t, double x) noexcept {
  if (is_nan(x)) return x;
  const double a = 1.0 / (1.0 + std::exp(-t.rising * (x - t.left)));
  const double b = 1.0 / (1.0 + std::exp(-t.falling * (x - t.right)));
  return t.height * std::fabs(a - b);
}

inline double membership_of(const SigmoidProduct& t, double x) noexcept {
  if (is_nan(x)) return x;
  // One division of the product of the denominators (bit-identical to fuzzylite).
  const double a = 1.0 + std::exp(-t.rising * (x - t.left));
  const double b = 1.0 + std::exp(-t.falling * (x - t.right));
  return t.height * 1.0 / (a * b);
}

inline double membership_of(const Spike& t, double x) noexcept {
  if (is_nan(x)) return x;
  return t.height * std::exp(-std::fabs(10.0 / t.width * (x - t.center)));
}

inline double membership_of(const SShape& t, double x) noexcept {
  if (is_nan(x)) return x;
  return t.height * s_shape(x, t.start, t.end);
}

inline double membership_of(const Trapezoid& t, double x) noexcept {
  if (is_nan(x)) return x;
  if (fl_lt(x, t.vertex_a) || fl_gt(x, t.vertex_d)) return t.height * 0.0;
  if (fl_lt(x, t.vertex_b)) {
    if (t.vertex_a == -INFINITY) return t.height * 1.0;
    return t.height * fl_min(1.0, (x - t.vertex_a) / (t.vertex_b - t.vertex_a));
  }
  if (fl_le(x, t.vertex_c)) return t.height * 1.0;
  if (fl_lt(x, t.vertex_d)) {
    if (t.vertex_d == INFINITY) return t.height * 1.0;
    return t.height * (t.vertex_d - x) / (t.vertex_d - t.vertex_c);
  }
  if (t.vertex_d == INFINITY) return t.height * 1.0;
  return t.height * 0.0;
}

inline double membership_of(const Triangle& t, double x) noexcept {
  if (is_nan(x)) return x;
  if (fl_lt(x, t.vertex_a) || fl_gt(x, t.vertex_c)) return t.height * 0.0;
  if (fl_eq(x, t.vertex_b)) return t.height * 1.0;
  if (fl_lt(x, t.vertex_b)) {
    if (t.vertex_a == -INFINITY) return t.height * 1.0;
    return t.height * (x - t.vertex_a) / (t.vertex_b - t.vertex_a);
  }
  if (t.vertex_c == INFINITY) return t.height * 1.0;
  return t.height * (t.vertex_c - x) / (t.vertex_c - t.vertex_b);
}

inline double membership_of(const ZShape& t, double x) noexcept {
  if (is_nan(x)) return x;
  return t.height * z_shape(x, t.start, t.end);
}

}  // namespace fuzzynav::fuzzy::detail
