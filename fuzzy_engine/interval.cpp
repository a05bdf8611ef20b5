// SPDX-License-Identifier: GPL-3.0-or-later
#include "fuzzy_engine/interval.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <vector>

#include "fuzzy_engine/fl_compare.hpp"
#include "fuzzy_engine/detail/term_membership.hpp"
#include "fuzzy_engine/membership.hpp"
#include "fuzzy_engine/operators.hpp"

namespace fuzzynav::fuzzy::interval {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Outward widening of every computed bound: the engine may evaluate the same formula in a
// different order (a few ulps apart), and one-sided limits at jumps are taken one ulp away.
// 1e-12 relative (plus 1e-15 absolute near zero) is far above those errors and far below any
// threshold a user states.
Interval widen(Interval v) {
  if (!(v.lo <= v.hi)) return Interval::everything();
  v.lo -= 1e-12 * std::fabs(v.lo) + 1e-15;
  v.hi += 1e-12 * std::fabs(v.hi) + 1e-15;
  return v;
}

// The range of f over [x.lo, x.hi] for an f that is monotone between consecutive points of
// `critical` (unsorted; non-finite ones ignored): the hull of f at the ends, at each critical
// point inside and one ulp either side of it (the one-sided limits at a jump).
//
// With `tolerance` > 0, for the engine's functions that branch with fuzzylite's tolerance (x
// "equals" c within 1e-6, fl_compare.hpp): such a function switches formula at c - 1e-6
// and c + 1e-6, not at c, and may leave its monotone piece in between (a Triangle is slightly
// negative just left of its first vertex), so c - tolerance and c + tolerance count as critical
// points too.
template <typename F>
Interval by_pieces(const F& f, Interval x, std::span<const double> critical, double tolerance = 0.0) {
  double lo = kInf;
  double hi = -kInf;
  bool nan = false;
  const auto add = [&](double at) {
    const double v = f(at);
    if (std::isnan(v)) nan = true;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  const auto add_critical = [&](double c) {
    if (!std::isfinite(c) || c < x.lo || c > x.hi) return;
    add(c);
    if (c > x.lo) add(std::nextafter(c, -kInf));
    if (c < x.hi) add(std::nextafter(c, kInf));
  };
  add(x.lo);
  add(x.hi);
  for (double c : critical) {
    add_critical(c);
    if (tolerance > 0.0) {
      add_critical(c - tolerance);
      add_critical(c + tolerance);
    }
  }
  if (nan) return Interval::everything();
  return widen({lo, hi});
}

template <typename F>
Interval by_pieces(const F& f, Interval x, std::initializer_list<double> critical, double tolerance = 0.0) {
  return by_pieces(f, x, std::span<const double>(critical.begin(), critical.size()), tolerance);
}

// Interval product, sound for any signs.
Interval multiply(Interval a, Interval b) {
  const double p[] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  for (double v : p)
    if (std::isnan(v)) return Interval::everything();
  return widen(
      {*std::min_element(std::begin(p), std::end(p)), *std::max_element(std::begin(p), std::end(p))});
}

// A logistic factor of SigmoidDifference and SigmoidProduct, bounded on its own (the terms'
// memberships themselves come from fuzzy::membership).
double logistic(double slope, double inflection, double x) {
  return 1.0 / (1.0 + std::exp(-slope * (x - inflection)));
}

// Scales an interval by a height that may be negative.
Interval times(double height, Interval v) {
  if (std::isnan(height)) return Interval::everything();
  return height >= 0 ? widen({height * v.lo, height * v.hi}) : widen({height * v.hi, height * v.lo});
}

bool in_unit(Interval v) { return v.lo >= 0.0 && v.hi <= 1.0; }

}  // namespace

Interval Interval::everything() { return {-kInf, kInf}; }

bool Interval::is_bounded() const { return std::isfinite(lo) && std::isfinite(hi); }

Interval hull(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }

// ---------------------------------------------------------------------------------------------
// Intervals

Interval membership(const TermShape& shape, Interval x, std::span<const Interval> inputs) {
  if (std::isnan(x.lo) || std::isnan(x.hi) || x.lo > x.hi) return Interval::everything();
  // The engine's own point function: the bounds are sound for exactly what the engine computes.
  const auto at = [&shape](double v) { return fuzzy::membership(shape, v); };
  constexpr double tol = detail::kMachEps;
  struct Visitor {
    Interval x;
    std::span<const Interval> inputs;
    decltype(at)& f;
    Interval operator()(const Bell& t) const { return by_pieces(f, x, {t.center}); }
    Interval operator()(const Binary& t) const { return by_pieces(f, x, {t.start}, tol); }
    Interval operator()(const Concave& t) const { return by_pieces(f, x, {t.end, t.inflection}, tol); }
    Interval operator()(const Constant& t) const { return Interval::point(t.value); }
    Interval operator()(const Cosine& t) const {
      return by_pieces(f, x, {t.center - 0.5 * t.width, t.center, t.center + 0.5 * t.width}, tol);
    }
    Interval operator()(const Discrete& t) const {
      // Linear between consecutive points (a repeated x is a jump). The engine needs the
      // points sorted by x (compile() rejects others); unsorted, nothing is known.
      std::vector<double> xs;
      xs.reserve(t.points.size());
      for (const auto& p : t.points) {
        if (!xs.empty() && !(p.first >= xs.back())) return Interval::everything();
        xs.push_back(p.first);
      }
      return by_pieces(f, x, std::span<const double>(xs), tol);
    }
    Interval operator()(const Gaussian& t) const { return by_pieces(f, x, {t.mean}); }
    Interval operator()(const GaussianProduct& t) const {
      // Log-concave (a product of log-concave factors), so unimodal: increasing up to its mode
      // set and decreasing after it. With mean_a <= mean_b the mode set is [mean_a, mean_b];
      // otherwise it is the point where the two half-Gaussians' log-slopes cancel.
      if (t.mean_a <= t.mean_b) return by_pieces(f, x, {t.mean_a, t.mean_b}, tol);
      const double wa = 1.0 / (t.standard_deviation_a * t.standard_deviation_a);
      const double wb = 1.0 / (t.standard_deviation_b * t.standard_deviation_b);
      const double mode = (t.mean_a * wa + t.mean_b * wb) / (wa + wb);
      return by_pieces(f, x, {t.mean_b, mode, t.mean_a}, tol);
    }
    Interval operator()(const Linear& t) const {
      const std::size_t n = inputs.size();
      if (t.coefficients.size() != n && t.coefficients.size() != n + 1) return Interval::everything();
      Interval sum = Interval::point(t.coefficients.size() == n + 1 ? t.coefficients.back() : 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        const Interval term = multiply(Interval::point(t.coefficients[i]), inputs[i]);
        sum = {sum.lo + term.lo, sum.hi + term.hi};
      }
      return std::isnan(sum.lo) || std::isnan(sum.hi) ? Interval::everything() : widen(sum);
    }
    Interval operator()(const PiShape& t) const {
      const bool ordered =
          t.bottom_left <= t.top_left && t.top_left <= t.top_right && t.top_right <= t.bottom_right;
      if (ordered)
        return by_pieces(f, x,
                         {t.bottom_left, 0.5 * (t.bottom_left + t.top_left), t.top_left, t.top_right,
                          0.5 * (t.top_right + t.bottom_right), t.bottom_right},
                         tol);
      // Rising and falling parts overlap: bound the engine's two factors separately.
      const auto s = [&](double v) { return detail::s_shape(v, t.bottom_left, t.top_left); };
      const auto z = [&](double v) { return detail::z_shape(v, t.top_right, t.bottom_right); };
      const Interval sb =
          by_pieces(s, x, {t.bottom_left, 0.5 * (t.bottom_left + t.top_left), t.top_left}, tol);
      const Interval zb =
          by_pieces(z, x, {t.top_right, 0.5 * (t.top_right + t.bottom_right), t.bottom_right}, tol);
      return times(t.height, multiply(sb, zb));
    }
    Interval operator()(const Ramp& t) const { return by_pieces(f, x, {t.start, t.end}, tol); }
    Interval operator()(const Rectangle& t) const { return by_pieces(f, x, {t.start, t.end}, tol); }
    Interval operator()(const Sigmoid&) const { return by_pieces(f, x, {}); }
    Interval operator()(const SigmoidDifference& t) const {
      const Interval a = by_pieces([&](double v) { return logistic(t.rising, t.left, v); }, x, {});
      const Interval b = by_pieces([&](double v) { return logistic(t.falling, t.right, v); }, x, {});
      Interval d{a.lo - b.hi, a.hi - b.lo};
      if (d.lo >= 0) {
      } else if (d.hi <= 0) {
        d = {-d.hi, -d.lo};
      } else {
        d = {0.0, std::max(-d.lo, d.hi)};
      }
      return times(t.height, d);
    }
    Interval operator()(const SigmoidProduct& t) const {
      // Log-concave (log of a logistic is concave), so unimodal; the mode is where
      // d/dx log f = rising * (1 - a) + falling * (1 - b) crosses zero, a decreasing function.
      const auto slope = [&](double v) {
        return t.rising * (1.0 - logistic(t.rising, t.left, v)) +
               t.falling * (1.0 - logistic(t.falling, t.right, v));
      };
      double lo = x.lo;
      double hi = x.hi;
      if (slope(lo) <= 0.0 || slope(hi) >= 0.0) return by_pieces(f, x, {});
      for (int k = 0; k < 200 && lo < hi; ++k) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (slope(mid) > 0.0 ? lo : hi) = mid;
      }
      return by_pieces(f, x, {lo, hi});
    }
    Interval operator()(const Spike& t) const { return by_pieces(f, x, {t.center}); }
    Interval operator()(const SShape& t) const {
      return by_pieces(f, x, {t.start, 0.5 * (t.start + t.end), t.end}, tol);
    }
    Interval operator()(const Trapezoid& t) const {
      return by_pieces(f, x, {t.vertex_a, t.vertex_b, t.vertex_c, t.vertex_d}, tol);
    }
    Interval operator()(const Triangle& t) const {
      return by_pieces(f, x, {t.vertex_a, t.vertex_b, t.vertex_c}, tol);
    }
    Interval operator()(const ZShape& t) const {
      return by_pieces(f, x, {t.start, 0.5 * (t.start + t.end), t.end}, tol);
    }
    // A formula can be anything (and read other variables): nothing is known about it.
    Interval operator()(const Function&) const { return Interval::everything(); }
  };
  return std::visit(Visitor{x, inputs, at}, shape);
}

Interval hedge(Hedge h, Interval degree) {
  const auto f = [h](double v) { return fuzzy::hedge(h, v); };
  switch (h) {
    case Hedge::Any:
      return Interval::point(1.0);
    case Hedge::Not:
      return by_pieces(f, degree, {});
    case Hedge::Very:
    case Hedge::Somewhat:
      return by_pieces(f, degree, {0.0});
    case Hedge::Extremely:
    case Hedge::Seldom:
      return by_pieces(f, degree, {0.0, 0.5, 1.0}, detail::kMachEps);  // they branch at 0.5 (+- 1e-6)
  }
  return Interval::everything();
}

Interval hedges(std::span<const Hedge> list, Interval degree) {
  for (auto it = list.rbegin(); it != list.rend(); ++it) degree = hedge(*it, degree);
  return degree;
}

Interval tnorm(TNorm norm, Interval a, Interval b) {
  // Every T-norm is nondecreasing in both arguments on [0, 1]^2 (fuzzylite's tolerant case
  // distinctions keep that: they switch to a larger value, never a smaller one); Minimum and
  // BoundedDifference are so on all of R^2. So the ends bound the result.
  const bool monotone_everywhere = norm == TNorm::Minimum || norm == TNorm::BoundedDifference;
  if (!monotone_everywhere && !(in_unit(a) && in_unit(b))) return Interval::everything();
  const double lo = fuzzy::tnorm(norm, a.lo, b.lo);
  const double hi = fuzzy::tnorm(norm, a.hi, b.hi);
  if (std::isnan(lo) || std::isnan(hi)) return Interval::everything();
  return widen({lo, hi});
}

Interval snorm(SNorm norm, Interval a, Interval b) {
  const bool monotone_everywhere = norm == SNorm::Maximum || norm == SNorm::BoundedSum ||
                                   norm == SNorm::UnboundedSum || norm == SNorm::NormalizedSum;
  if (!monotone_everywhere && !(in_unit(a) && in_unit(b))) return Interval::everything();
  const double lo = fuzzy::snorm(norm, a.lo, b.lo);
  const double hi = fuzzy::snorm(norm, a.hi, b.hi);
  if (std::isnan(lo) || std::isnan(hi)) return Interval::everything();
  return widen({lo, hi});
}

Interval scale(double weight, Interval degree) { return times(weight, degree); }

}  // namespace fuzzynav::fuzzy::interval
