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
#include <cstdint>
#include <cstring>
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

// Triangle, Trapezoid, SShape and ZShape (with Gaussian the common input terms) without branches: with
// inputs spread over the range, the case distinctions below are as good as random, and a
// mispredicted branch costs more than computing every case. Every candidate is computed with
// the same expression as in fuzzylite's branch (so the result is bit-identical) and the
// conditions select one; the conditions are fuzzylite's, in its order (the first that holds
// wins, so they are applied last to first). `|` and `&` instead of `||` and `&&`: no branches.
inline double pick(bool condition, double a, double b) noexcept {
  std::uint64_t ua, ub;
  std::memcpy(&ua, &a, sizeof ua);
  std::memcpy(&ub, &b, sizeof ub);
  const std::uint64_t mask = 0 - static_cast<std::uint64_t>(condition);
  const std::uint64_t u = (ua & mask) | (ub & ~mask);
  double r;
  std::memcpy(&r, &u, sizeof r);
  return r;
}
// fl_eq/fl_lt/fl_gt/fl_le for a non-NaN x (then fl_eq's "both NaN" case is false).
inline bool eq_nb(double x, double b) noexcept { return (x == b) | (std::fabs(x - b) < kMachEps); }
inline bool lt_nb(double x, double b) noexcept { return !eq_nb(x, b) & (x < b); }
inline bool gt_nb(double x, double b) noexcept { return !eq_nb(x, b) & (x > b); }
inline bool le_nb(double x, double b) noexcept { return eq_nb(x, b) | (x < b); }

// s_shape and z_shape for a non-NaN x (the callers check), branch-free as above.
inline double s_shape(double x, double start, double end) noexcept {
  const double r1 = (x - start) / (end - start), r2 = (x - end) / (end - start);
  double v = pick(lt_nb(x, end), 1.0 - 2.0 * r2 * r2, 1.0);
  v = pick(le_nb(x, 0.5 * (start + end)), 2.0 * r1 * r1, v);
  return pick(le_nb(x, start), 0.0, v);
}

inline double z_shape(double x, double start, double end) noexcept {
  const double r1 = (x - start) / (end - start), r2 = (x - end) / (end - start);
  double v = pick(lt_nb(x, end), 2.0 * r2 * r2, 0.0);
  v = pick(le_nb(x, 0.5 * (start + end)), 1.0 - 2.0 * r1 * r1, v);
  return pick(le_nb(x, start), 1.0, v);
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

// The cases of fuzzylite's Trapezoid, first to last:
// x < a or x > d: 0; x < b: rising (1 for a = -inf); x <= c: 1; x < d: falling (1 for
// d = inf); else (x within 1e-6 of d) 1 for d = inf, 0.
inline double membership_of(const Trapezoid& t, double x) noexcept {
  const double a = t.vertex_a, b = t.vertex_b, c = t.vertex_c, d = t.vertex_d, h = t.height;
  const double zero = h * 0.0, one = h * 1.0;
  const double rising = pick(a == -INFINITY, one, h * fl_min(1.0, (x - a) / (b - a)));
  const double falling = pick(d == INFINITY, one, h * (d - x) / (d - c));
  double v = pick(d == INFINITY, one, zero);
  v = pick(lt_nb(x, d), falling, v);
  v = pick(le_nb(x, c), one, v);
  v = pick(lt_nb(x, b), rising, v);
  v = pick(lt_nb(x, a) | gt_nb(x, d), zero, v);
  return pick(is_nan(x), x, v);
}

inline double membership_of(const Triangle& t, double x) noexcept {
  const double a = t.vertex_a, b = t.vertex_b, c = t.vertex_c, h = t.height;
  const double zero = h * 0.0, one = h * 1.0;
  const double left = pick(a == -INFINITY, one, h * (x - a) / (b - a));
  const double right = pick(c == INFINITY, one, h * (c - x) / (c - b));
  double v = pick(lt_nb(x, b), left, right);
  v = pick(eq_nb(x, b), one, v);
  v = pick(lt_nb(x, a) | gt_nb(x, c), zero, v);
  return pick(is_nan(x), x, v);
}

inline double membership_of(const ZShape& t, double x) noexcept {
  if (is_nan(x)) return x;
  return t.height * z_shape(x, t.start, t.end);
}

}  // namespace fuzzynav::fuzzy::detail
