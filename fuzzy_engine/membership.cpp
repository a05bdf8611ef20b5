// SPDX-License-Identifier: GPL-3.0-or-later
#include "fuzzy_engine/membership.hpp"

#include <cmath>
#include <variant>

#include "fuzzy_engine/fl_compare.hpp"
#include "fuzzy_engine/function.hpp"

#include "fuzzy_engine/detail/term_membership.hpp"

namespace fuzzynav::fuzzy {

double membership(const TermShape& shape, double x, std::span<const double> inputs,
                  std::span<const double> outputs) noexcept {
  return std::visit(
      [&](const auto& term) -> double {
        using T = std::decay_t<decltype(term)>;
        if constexpr (std::is_same_v<T, Linear>) {
          return detail::membership_of(term, inputs);
        } else if constexpr (std::is_same_v<T, Function>) {
          return evaluate_function(term.program, x, inputs, outputs);
        } else {
          return detail::membership_of(term, x);
        }
      },
      shape);
}

double membership(const TermShape& shape, double x, std::span<const double> inputs) noexcept {
  return membership(shape, x, inputs, {});
}

bool is_monotonic(const TermShape& shape) noexcept {
  return std::holds_alternative<Concave>(shape) || std::holds_alternative<Ramp>(shape) ||
         std::holds_alternative<Sigmoid>(shape) || std::holds_alternative<SShape>(shape) ||
         std::holds_alternative<ZShape>(shape);
}

// fuzzylite's Tsukamoto values of the monotonic terms, established by experiment against the
// library (tests/fuzzy_engine/test_engine_vs_fuzzylite.cpp checks them through whole engines).
// They ignore the term's height and are not always inverses of the membership function:
// docs/engine.md lists the surprises.
double tsukamoto(const TermShape& shape, double degree, double minimum, double maximum,
                 std::span<const double> inputs, std::span<const double> outputs) noexcept {
  const double w = degree;
  if (const auto* ramp = std::get_if<Ramp>(&shape)) return (ramp->end - ramp->start) * w + ramp->start;
  if (const auto* sigmoid = std::get_if<Sigmoid>(&shape)) {
    // The inverse, except within 1e-6 of 0 and 1 where it diverges: the range's ends.
    if (detail::fl_eq(w, 0.0)) return sigmoid->slope < 0.0 ? maximum : minimum;
    if (detail::fl_eq(w, 1.0)) return sigmoid->slope < 0.0 ? minimum : maximum;
    return sigmoid->inflection - std::log(1.0 / w - 1.0) / sigmoid->slope;
  }
  if (const auto* s_shape = std::get_if<SShape>(&shape)) {
    // Two candidates (one per half of the S); the one whose membership is closer to w.
    const double d = s_shape->end - s_shape->start;
    const double a = s_shape->start + std::sqrt(0.5 * w * d * d);
    const double b = s_shape->end + std::sqrt(-0.5 * (w - 1.0) * d * d);
    return std::fabs(w - membership(shape, a)) < std::fabs(w - membership(shape, b)) ? a : b;
  }
  if (const auto* z_shape = std::get_if<ZShape>(&shape)) {
    const double d = z_shape->end - z_shape->start;
    const double a = z_shape->start + std::sqrt(-0.5 * (w - 1.0) * d * d);
    const double b = z_shape->end + std::sqrt(0.5 * w * d * d);
    return std::fabs(w - membership(shape, a)) < std::fabs(w - membership(shape, b)) ? a : b;
  }
  if (const auto* concave = std::get_if<Concave>(&shape)) {
    const double i = concave->inflection, e = concave->end;
    return (i - e) / membership(shape, w) + 2.0 * e - i;
  }
  return membership(shape, w, inputs, outputs);  // fuzzylite's Term::tsukamoto: membership(w)
}

}  // namespace fuzzynav::fuzzy
