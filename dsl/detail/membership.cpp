// SPDX-License-Identifier: GPL-3.0-or-later
#include "dsl/detail/membership.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>
#include <vector>

namespace fuzzynav::dsl::detail {
namespace {
using namespace fuzzynav::fuzzy;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double s_shape(double x, double start, double end) {
  if (x <= start) return 0.0;
  if (x >= end) return 1.0;
  const double middle = 0.5 * (start + end);
  if (x <= middle) return 2.0 * std::pow((x - start) / (end - start), 2);
  return 1.0 - 2.0 * std::pow((x - end) / (end - start), 2);
}
double logistic(double x, double inflection, double slope) {
  return 1.0 / (1.0 + std::exp(-slope * (x - inflection)));
}

struct Membership {
  double x;
  double operator()(const Bell& t) const {
    return t.height / (1.0 + std::pow(std::abs((x - t.center) / t.width), 2.0 * t.slope));
  }
  double operator()(const Binary& t) const {
    const bool on = (t.direction > t.start && x >= t.start) || (t.direction < t.start && x <= t.start);
    return on ? t.height : 0.0;
  }
  double operator()(const Concave& t) const {
    if (t.inflection <= t.end)
      return x < t.end ? t.height * (t.end - t.inflection) / (2 * t.end - t.inflection - x) : t.height;
    return x > t.end ? t.height * (t.inflection - t.end) / (t.inflection - 2 * t.end + x) : t.height;
  }
  double operator()(const Constant& t) const { return t.value; }
  double operator()(const Cosine& t) const {
    if (x < t.center - 0.5 * t.width || x > t.center + 0.5 * t.width) return 0.0;
    return t.height * 0.5 * (1.0 + std::cos(2.0 / t.width * std::numbers::pi * (x - t.center)));
  }
  double operator()(const Discrete& t) const {
    if (t.points.empty()) return kNaN;
    if (x <= t.points.front().first) return t.height * t.points.front().second;
    if (x >= t.points.back().first) return t.height * t.points.back().second;
    const auto upper = std::upper_bound(t.points.begin(), t.points.end(), x,
                                        [](double value, const auto& point) { return value < point.first; });
    const auto lower = upper - 1;
    const double span = upper->first - lower->first;
    const double fraction = span > 0 ? (x - lower->first) / span : 0.0;
    return t.height * (lower->second + fraction * (upper->second - lower->second));
  }
  double operator()(const Gaussian& t) const {
    return t.height *
           std::exp(-(x - t.mean) * (x - t.mean) / (2.0 * t.standard_deviation * t.standard_deviation));
  }
  double operator()(const GaussianProduct& t) const {
    const double a = x < t.mean_a ? std::exp(-(x - t.mean_a) * (x - t.mean_a) /
                                             (2 * t.standard_deviation_a * t.standard_deviation_a))
                                  : 1.0;
    const double b = x > t.mean_b ? std::exp(-(x - t.mean_b) * (x - t.mean_b) /
                                             (2 * t.standard_deviation_b * t.standard_deviation_b))
                                  : 1.0;
    return t.height * a * b;
  }
  double operator()(const Linear&) const { return kNaN; }
  double operator()(const Function&) const { return kNaN; }  // not checked (warnings skip it)
  double operator()(const PiShape& t) const {
    return t.height * s_shape(x, t.bottom_left, t.top_left) * (1.0 - s_shape(x, t.top_right, t.bottom_right));
  }
  double operator()(const Ramp& t) const {
    if (t.start == t.end) return 0.0;
    if (t.start < t.end)
      return x <= t.start ? 0.0 : x >= t.end ? t.height : t.height * (x - t.start) / (t.end - t.start);
    return x >= t.start ? 0.0 : x <= t.end ? t.height : t.height * (t.start - x) / (t.start - t.end);
  }
  double operator()(const Rectangle& t) const { return x >= t.start && x <= t.end ? t.height : 0.0; }
  double operator()(const Sigmoid& t) const { return t.height * logistic(x, t.inflection, t.slope); }
  double operator()(const SigmoidDifference& t) const {
    return t.height * std::abs(logistic(x, t.left, t.rising) - logistic(x, t.right, t.falling));
  }
  double operator()(const SigmoidProduct& t) const {
    return t.height * logistic(x, t.left, t.rising) * logistic(x, t.right, t.falling);
  }
  double operator()(const Spike& t) const {
    return t.height * std::exp(-std::abs(10.0 / t.width * (x - t.center)));
  }
  double operator()(const SShape& t) const { return t.height * s_shape(x, t.start, t.end); }
  double operator()(const Trapezoid& t) const {
    if (x < t.vertex_a || x > t.vertex_d) return 0.0;
    if (x < t.vertex_b)
      return t.vertex_a == t.vertex_b ? t.height : t.height * (x - t.vertex_a) / (t.vertex_b - t.vertex_a);
    if (x <= t.vertex_c) return t.height;
    return t.vertex_c == t.vertex_d ? t.height : t.height * (t.vertex_d - x) / (t.vertex_d - t.vertex_c);
  }
  double operator()(const Triangle& t) const {
    if (x < t.vertex_a || x > t.vertex_c) return 0.0;
    if (x == t.vertex_b) return t.height;
    if (x < t.vertex_b)
      return t.vertex_a == t.vertex_b ? t.height : t.height * (x - t.vertex_a) / (t.vertex_b - t.vertex_a);
    return t.vertex_b == t.vertex_c ? t.height : t.height * (t.vertex_c - x) / (t.vertex_c - t.vertex_b);
  }
  double operator()(const ZShape& t) const { return t.height * (1.0 - s_shape(x, t.start, t.end)); }
};

// The x positions where a shape has a peak or a corner.
std::vector<double> characteristic_points(const TermShape& shape) {
  return std::visit(
      [](const auto& t) -> std::vector<double> {
        using T = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<T, Bell> || std::is_same_v<T, Cosine> || std::is_same_v<T, Spike>)
          return {t.center};
        else if constexpr (std::is_same_v<T, Binary>)
          return {t.start};
        else if constexpr (std::is_same_v<T, Concave>)
          return {t.inflection, t.end};
        else if constexpr (std::is_same_v<T, Discrete>) {
          std::vector<double> xs;
          for (const auto& point : t.points) xs.push_back(point.first);
          return xs;
        } else if constexpr (std::is_same_v<T, Gaussian>)
          return {t.mean};
        else if constexpr (std::is_same_v<T, GaussianProduct>)
          return {t.mean_a, t.mean_b};
        else if constexpr (std::is_same_v<T, PiShape>)
          return {t.top_left, t.top_right};
        else if constexpr (std::is_same_v<T, Ramp> || std::is_same_v<T, Rectangle> ||
                           std::is_same_v<T, SShape> || std::is_same_v<T, ZShape>)
          return {t.start, t.end};
        else if constexpr (std::is_same_v<T, Sigmoid>)
          return {t.inflection};
        else if constexpr (std::is_same_v<T, SigmoidDifference> || std::is_same_v<T, SigmoidProduct>)
          return {t.left, t.right, 0.5 * (t.left + t.right)};
        else if constexpr (std::is_same_v<T, Trapezoid>)
          return {t.vertex_b, t.vertex_c};
        else if constexpr (std::is_same_v<T, Triangle>)
          return {t.vertex_b};
        else
          return {};
      },
      shape);
}
}  // namespace

double membership(const TermShape& shape, double x) { return std::visit(Membership{x}, shape); }

double max_membership(const TermShape& shape, double minimum, double maximum) {
  constexpr int kSamples = 1000;  // dense enough for a warning; peaks are checked exactly below
  double best = 0.0;
  for (int i = 0; i <= kSamples; ++i) {
    const double x = minimum + (maximum - minimum) * i / kSamples;
    best = std::max(best, membership(shape, x));
  }
  for (double x : characteristic_points(shape))
    if (x >= minimum && x <= maximum) best = std::max(best, membership(shape, x));
  return best;
}

double height_of(const TermShape& shape) {
  return std::visit(
      [](const auto& t) -> double {
        if constexpr (requires { t.height; })
          return t.height;
        else
          return 1.0;
      },
      shape);
}

}  // namespace fuzzynav::dsl::detail
