// SPDX-License-Identifier: GPL-3.0-or-later
// Every term type at its characteristic points (peaks, shoulders, inflections, outside the
// range, NaN and infinite input). Expected values come from the textbook definitions,
// computed here independently of the engine's code.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "fuzzy_engine/membership.hpp"

namespace fz = fuzzynav::fuzzy;
using fz::membership;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Expected values below are either exact binary fractions (compared exactly) or closed forms
// evaluated with other operations than the engine's; 1e-14 absorbs their rounding.
constexpr double kEps = 1e-14;
bool near(double a, double b) { return std::fabs(a - b) <= kEps; }
}  // namespace

TEST_CASE("Triangle: peak, shoulders, feet, outside, NaN, inf, height", "[terms]") {
  const fz::TermShape t = fz::Triangle{0.0, 1.0, 2.0};
  CHECK(membership(t, 1.0) == 1.0);
  CHECK(membership(t, 0.5) == 0.5);
  CHECK(membership(t, 1.5) == 0.5);
  CHECK(membership(t, 0.0) == 0.0);
  CHECK(membership(t, 2.0) == 0.0);
  CHECK(membership(t, -1.0) == 0.0);
  CHECK(membership(t, 3.0) == 0.0);
  CHECK(std::isnan(membership(t, kNaN)));
  CHECK(membership(t, kInf) == 0.0);
  CHECK(membership(t, -kInf) == 0.0);
  CHECK(membership(fz::Triangle{0.0, 1.0, 2.0, 0.5}, 1.0) == 0.5);
  // fuzzylite's 1e-6 tolerance: within 1e-6 of the peak the degree is exactly 1.
  CHECK(membership(t, 1.0 + 5e-7) == 1.0);
  CHECK(membership(t, 1.0 + 2e-6) < 1.0);
}

TEST_CASE("Trapezoid: plateau, shoulders, outside, infinite vertices", "[terms]") {
  const fz::TermShape t = fz::Trapezoid{0.0, 1.0, 2.0, 3.0};
  CHECK(membership(t, 1.0) == 1.0);
  CHECK(membership(t, 1.5) == 1.0);
  CHECK(membership(t, 2.0) == 1.0);
  CHECK(membership(t, 0.5) == 0.5);
  CHECK(membership(t, 2.5) == 0.5);
  CHECK(membership(t, -0.5) == 0.0);
  CHECK(membership(t, 3.5) == 0.0);
  CHECK(std::isnan(membership(t, kNaN)));
  CHECK(membership(t, kInf) == 0.0);
  const fz::TermShape open_right = fz::Trapezoid{0.0, 1.0, 2.0, kInf};
  CHECK(membership(open_right, 100.0) == 1.0);
  const fz::TermShape open_left = fz::Trapezoid{-kInf, -kInf, 0.0, 1.0};
  CHECK(membership(open_left, -100.0) == 1.0);
}

TEST_CASE("Gaussian and GaussianProduct: peak, inflection points, tails", "[terms]") {
  const fz::TermShape g = fz::Gaussian{2.0, 0.5};
  CHECK(membership(g, 2.0) == 1.0);
  // The inflection points mean +- sd have degree exp(-1/2).
  CHECK(near(membership(g, 2.5), std::exp(-0.5)));
  CHECK(near(membership(g, 1.5), std::exp(-0.5)));
  CHECK(near(membership(g, 3.0), std::exp(-2.0)));
  CHECK(membership(g, kInf) == 0.0);
  CHECK(membership(g, -kInf) == 0.0);
  CHECK(std::isnan(membership(g, kNaN)));
  CHECK(near(membership(fz::Gaussian{2.0, 0.5, 0.25}, 2.5), 0.25 * std::exp(-0.5)));

  const fz::TermShape gp = fz::GaussianProduct{0.0, 1.0, 2.0, 0.5};
  CHECK(membership(gp, 0.0) == 1.0);  // plateau between the means
  CHECK(membership(gp, 1.0) == 1.0);
  CHECK(membership(gp, 2.0) == 1.0);
  CHECK(near(membership(gp, -1.0), std::exp(-0.5)));
  CHECK(near(membership(gp, 2.5), std::exp(-0.5)));
  CHECK(std::isnan(membership(gp, kNaN)));
}

TEST_CASE("Bell: center, half-height at center +- width", "[terms]") {
  const fz::TermShape b = fz::Bell{1.0, 2.0, 3.0};
  CHECK(membership(b, 1.0) == 1.0);
  CHECK(near(membership(b, 3.0), 0.5));
  CHECK(near(membership(b, -1.0), 0.5));
  CHECK(near(membership(b, 5.0), 1.0 / (1.0 + std::pow(2.0, 6.0))));
  CHECK(membership(b, kInf) == 0.0);
  CHECK(std::isnan(membership(b, kNaN)));
}

TEST_CASE("Sigmoid, SigmoidDifference, SigmoidProduct: inflection and limits", "[terms]") {
  const fz::TermShape s = fz::Sigmoid{1.0, 4.0};
  CHECK(membership(s, 1.0) == 0.5);
  CHECK(near(membership(s, 1.5), 1.0 / (1.0 + std::exp(-2.0))));
  CHECK(membership(s, kInf) == 1.0);
  CHECK(membership(s, -kInf) == 0.0);
  CHECK(std::isnan(membership(s, kNaN)));
  CHECK(membership(fz::Sigmoid{1.0, -4.0}, kInf) == 0.0);  // falling

  // A bump rising at -1 and falling at +1 (both slopes 10).
  const auto logistic = [](double z) { return 1.0 / (1.0 + std::exp(-z)); };
  const fz::TermShape d = fz::SigmoidDifference{-1.0, 10.0, 10.0, 1.0};
  CHECK(near(membership(d, 0.0), logistic(10.0) - logistic(-10.0)));
  CHECK(near(membership(d, -1.0), 0.5 - logistic(-20.0)));
  CHECK(near(membership(d, 5.0), std::fabs(logistic(60.0) - logistic(40.0))));
  const fz::TermShape p = fz::SigmoidProduct{-1.0, 10.0, -10.0, 1.0};
  CHECK(near(membership(p, 0.0), logistic(10.0) * logistic(10.0)));
  CHECK(near(membership(p, 1.0), logistic(20.0) * 0.5));
  CHECK(membership(p, kInf) == 0.0);
  CHECK(std::isnan(membership(p, kNaN)));
}

TEST_CASE("SShape, ZShape, PiShape: feet, midpoints, tops", "[terms]") {
  const fz::TermShape s = fz::SShape{0.0, 2.0};
  CHECK(membership(s, 0.0) == 0.0);
  CHECK(membership(s, 0.5) == 0.125);  // 2 (0.5/2)^2
  CHECK(membership(s, 1.0) == 0.5);    // the inflection
  CHECK(membership(s, 1.5) == 0.875);  // 1 - 2 (0.5/2)^2
  CHECK(membership(s, 2.0) == 1.0);
  CHECK(membership(s, kInf) == 1.0);
  CHECK(membership(s, -kInf) == 0.0);
  CHECK(std::isnan(membership(s, kNaN)));
  const fz::TermShape z = fz::ZShape{0.0, 2.0};
  CHECK(membership(z, 0.0) == 1.0);
  CHECK(membership(z, 0.5) == 0.875);
  CHECK(membership(z, 1.0) == 0.5);
  CHECK(membership(z, 1.5) == 0.125);
  CHECK(membership(z, 3.0) == 0.0);
  const fz::TermShape pi = fz::PiShape{0.0, 1.0, 2.0, 3.0};
  CHECK(membership(pi, 0.5) == 0.5);
  CHECK(membership(pi, 1.5) == 1.0);
  CHECK(membership(pi, 2.5) == 0.5);
  CHECK(membership(pi, -1.0) == 0.0);
  CHECK(membership(pi, 4.0) == 0.0);
  CHECK(std::isnan(membership(pi, kNaN)));
}

TEST_CASE("Ramp, Rectangle, Binary: edges and directions", "[terms]") {
  const fz::TermShape up = fz::Ramp{0.0, 2.0};
  CHECK(membership(up, -1.0) == 0.0);
  CHECK(membership(up, 0.5) == 0.25);
  CHECK(membership(up, 1.0) == 0.5);
  CHECK(membership(up, 3.0) == 1.0);
  const fz::TermShape down = fz::Ramp{2.0, 0.0};
  CHECK(membership(down, 0.5) == 0.75);
  CHECK(membership(down, -1.0) == 1.0);
  CHECK(membership(down, 3.0) == 0.0);
  CHECK(std::isnan(membership(up, kNaN)));
  const fz::TermShape r = fz::Rectangle{0.0, 1.0};
  CHECK(membership(r, 0.0) == 1.0);
  CHECK(membership(r, 0.5) == 1.0);
  CHECK(membership(r, 1.0) == 1.0);
  CHECK(membership(r, 1.5) == 0.0);
  CHECK(membership(r, kInf) == 0.0);
  const fz::TermShape b = fz::Binary{1.0, kInf};
  CHECK(membership(b, 0.0) == 0.0);
  CHECK(membership(b, 1.0) == 1.0);
  CHECK(membership(b, kInf) == 1.0);
  CHECK(membership(fz::Binary{1.0, -kInf}, 0.0) == 1.0);
}

TEST_CASE("Cosine, Spike, Concave: centers, half points, ends", "[terms]") {
  const fz::TermShape c = fz::Cosine{1.0, 2.0};
  CHECK(membership(c, 1.0) == 1.0);
  CHECK(near(membership(c, 1.5), 0.5));  // (1 + cos(pi/2)) / 2
  CHECK(near(membership(c, 2.0), 0.0));
  CHECK(membership(c, 2.5) == 0.0);
  CHECK(std::isnan(membership(c, kNaN)));
  const fz::TermShape s = fz::Spike{0.0, 1.0};
  CHECK(membership(s, 0.0) == 1.0);
  CHECK(near(membership(s, 0.1), std::exp(-1.0)));
  CHECK(near(membership(s, -0.2), std::exp(-2.0)));
  CHECK(membership(s, kInf) == 0.0);
  // Concave rising to 1 at `end`; half at `inflection`.
  const fz::TermShape k = fz::Concave{0.5, 1.0};
  CHECK(near(membership(k, 0.5), 0.5));
  CHECK(membership(k, 1.0) == 1.0);
  CHECK(membership(k, 2.0) == 1.0);
  CHECK(near(membership(k, 0.0), 0.5 / 1.5));
  CHECK(std::isnan(membership(k, kNaN)));
}

TEST_CASE("Constant, Linear, Discrete", "[terms]") {
  CHECK(membership(fz::Constant{0.3}, 7.0) == 0.3);
  CHECK(membership(fz::Constant{0.3}, kNaN) == 0.3);  // does not depend on x
  const std::vector<double> inputs{1.0, 2.0};
  CHECK(membership(fz::Linear{{2.0, 3.0, 1.0}}, 0.0, inputs) == 9.0);  // 2*1 + 3*2 + 1
  CHECK(membership(fz::Linear{{2.0, 3.0}}, 0.0, inputs) == 8.0);       // no constant
  const fz::TermShape d = fz::Discrete{{{0.0, 0.0}, {1.0, 1.0}, {2.0, 0.0}}};
  CHECK(membership(d, 0.5) == 0.5);
  CHECK(membership(d, 1.0) == 1.0);
  CHECK(membership(d, 1.75) == 0.25);
  CHECK(membership(d, -5.0) == 0.0);  // the end values continue outside
  CHECK(membership(d, 5.0) == 0.0);
  CHECK(std::isnan(membership(d, kNaN)));
}

TEST_CASE("Tsukamoto values of the monotonic terms invert them", "[terms]") {
  CHECK(fz::is_monotonic(fz::Ramp{0.0, 1.0}));
  CHECK_FALSE(fz::is_monotonic(fz::Triangle{0.0, 1.0, 2.0}));
  CHECK(fz::tsukamoto(fz::Ramp{1.0, 3.0}, 0.25, 0.0, 10.0) == 1.5);
  CHECK(fz::tsukamoto(fz::Ramp{3.0, 1.0}, 0.25, 0.0, 10.0) == 2.5);
  const fz::TermShape s = fz::Sigmoid{2.0, 3.0};
  const double x = fz::tsukamoto(s, 0.2, 0.0, 10.0);
  CHECK(near(membership(s, x), 0.2));
  CHECK(fz::tsukamoto(s, 1.0, 0.0, 10.0) == 10.0);  // diverges at 1: the range's end
  CHECK(fz::tsukamoto(s, 0.0, 0.0, 10.0) == 0.0);
  const fz::TermShape ss = fz::SShape{1.0, 3.0};
  CHECK(near(membership(ss, fz::tsukamoto(ss, 0.1, 0.0, 10.0)), 0.1));
}
