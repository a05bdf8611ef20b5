// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "fuzzy_engine/interval.hpp"
#include "fuzzy_engine/membership.hpp"
#include "fuzzy_engine/operators.hpp"

using namespace fuzzynav::fuzzy;
using interval::Interval;
using interval::membership;

namespace {

// Random instances of every term type usable in an antecedent (Linear is tested apart).
std::vector<TermShape> random_terms(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-2, 2);
  std::uniform_real_distribution<double> positive(0.05, 2);
  const double a = u(rng), b = u(rng), c = u(rng), d = u(rng);
  const double s1 = positive(rng), s2 = positive(rng), h = 0.5 + 0.25 * positive(rng);
  std::array<double, 4> v = {a, b, c, d};
  std::sort(v.begin(), v.end());
  return {Bell{a, s1, 2 * s2, h},
          Binary{a, b, h},
          Concave{a, b, h},
          Constant{a},
          Cosine{a, s1, h},
          Discrete{{{v[0], 0.2}, {v[1], 0.9}, {v[2], 0.1}, {v[3], 0.6}, {v[3], 0.3}}, h},  // one jump
          Gaussian{a, s1, h},
          GaussianProduct{a, s1, b, s2, h},  // either order of the means
          PiShape{v[0], v[1], v[2], v[3], h},
          PiShape{a, b, c, d, h},  // possibly overlapping or reversed
          Ramp{a, b, h},
          Rectangle{v[0], v[2], h},
          Sigmoid{a, 4 * b, h},
          SigmoidDifference{a, 4 * b, 4 * c, d, h},
          SigmoidProduct{a, 4 * b, 4 * c, d, h},
          Spike{a, s1, h},
          SShape{a, b, h},  // possibly reversed: a step
          Trapezoid{v[0], v[1], v[2], v[3], h},
          Trapezoid{v[0], v[0], v[2], v[2], h},  // vertical sides
          Triangle{v[0], v[1], v[3], h},
          Triangle{v[0], v[0], v[3], h},
          ZShape{a, b, h}};
}
}  // namespace

TEST_CASE("bounds follow the engine's 1e-6 tolerance at breakpoints", "[interval]") {
  // fuzzylite (and so the engine) treats x within 1e-6 of a vertex as equal to it: just left of
  // a Triangle's first vertex, x - a < 0 yet not "less than" a, so the rising formula gives a
  // slightly negative degree. Bounds that took the breakpoint at the vertex itself missed it.
  const Interval left_of_vertex{-2e-6, 0.0};
  const double dip = fuzzynav::fuzzy::membership(Triangle{0, 1, 2}, -0.999e-6);
  REQUIRE(dip < -0.9e-6);  // the engine's value this test is about
  CHECK(membership(Triangle{0, 1, 2}, left_of_vertex).contains(dip));
  CHECK(membership(Trapezoid{0, 1, 2, 3}, left_of_vertex)
            .contains(fuzzynav::fuzzy::membership(Trapezoid{0, 1, 2, 3}, -0.999e-6)));
  // `extremely` switches formula at 0.5 + 1e-6, where the value drops by about 4e-12.
  const Interval around_half{0.5, 0.5 + 2e-6};
  for (double x : {0.5, 0.5 + 0.999e-6, 0.5 + 1.001e-6, 0.5 + 2e-6})
    CHECK(interval::hedge(Hedge::Extremely, around_half).contains(hedge(Hedge::Extremely, x)));
  // Unsorted Discrete points (which compile() rejects) bound nothing.
  CHECK_FALSE(membership(Discrete{{{1, 1}, {0, 0}}}, {0, 1}).is_bounded());
}

TEST_CASE("membership bounds are sound for every term type", "[interval]") {
  std::mt19937_64 rng(20130601);
  std::uniform_real_distribution<double> u(-3, 3);
  std::uniform_real_distribution<double> width(0.001, 2);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    for (const TermShape& shape : random_terms(rng)) {
      const double lo = u(rng);
      const Interval x{lo, lo + width(rng)};
      const Interval b = membership(shape, x);
      // Dense samples, the ends and the exact breakpoints must all lie inside the bounds.
      for (int k = 0; k <= 400; ++k) {
        const double at = std::min(x.hi, x.lo + (x.hi - x.lo) * k / 400);
        const double m = fuzzynav::fuzzy::membership(shape, at);
        INFO("term type " << shape.index() << " on [" << x.lo << ", " << x.hi << "] at " << at);
        REQUIRE(b.contains(m));
        ++checked;
      }
    }
  }
  CHECK(checked > 1'000'000);
}

TEST_CASE("membership bounds are tight on monotone pieces", "[interval]") {
  // The bounds equal the true extremes up to the 1e-12 outward widening (plus the one-ulp
  // offset at jumps, which is the jump's value itself).
  const double eps = 1e-9;
  Interval b = membership(Gaussian{1, 0.5}, {0, 3});
  CHECK(b.hi == Approx(1.0).margin(eps));  // the peak at the mean is inside
  CHECK(b.lo == Approx(std::exp(-8.0)).margin(eps));
  b = membership(Gaussian{1, 0.5}, {1.5, 2});  // decreasing piece: the ends
  CHECK(b.hi == Approx(std::exp(-0.5)).margin(eps));
  CHECK(b.lo == Approx(std::exp(-2.0)).margin(eps));
  b = membership(Triangle{0, 1, 2}, {0.25, 1.5});
  CHECK(b.lo == Approx(0.25).margin(eps));
  CHECK(b.hi == Approx(1.0).margin(eps));
  b = membership(Rectangle{0, 1}, {0.5, 2});  // a jump down at 1
  CHECK(b.lo == Approx(0.0).margin(eps));
  CHECK(b.hi == Approx(1.0).margin(eps));
  b = membership(GaussianProduct{2, 1, 0, 1}, {-3, 5});  // means reversed: peak at 1
  CHECK(b.hi == Approx(std::exp(-0.5) * std::exp(-0.5)).margin(eps));
  b = membership(SigmoidProduct{0, 4, -4, 2}, {-1, 3});  // bump with its mode at 1
  const double at_mode = std::pow(1 / (1 + std::exp(-4.0)), 2);
  CHECK(b.hi == Approx(at_mode).margin(1e-7));
  CHECK(b.hi >= at_mode);
}

TEST_CASE("Linear bounds use the inputs' intervals", "[interval]") {
  const std::vector<Interval> inputs = {{0, 1}, {-1, 2}};
  const Interval b = membership(Linear{{2.0, -1.0, 0.5}}, {0, 0}, inputs);
  CHECK(b.lo == Approx(0 - 2 + 0.5).margin(1e-9));
  CHECK(b.hi == Approx(2 + 1 + 0.5).margin(1e-9));
  CHECK_FALSE(membership(Linear{{2.0}}, {0, 0}, inputs).is_bounded());
}

TEST_CASE("hedge and norm bounds are sound", "[interval]") {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(0, 1);
  const Hedge hedges[] = {Hedge::Not,       Hedge::Very,   Hedge::Somewhat,
                          Hedge::Extremely, Hedge::Seldom, Hedge::Any};
  const TNorm tnorms[] = {TNorm::Minimum,         TNorm::AlgebraicProduct, TNorm::BoundedDifference,
                          TNorm::DrasticProduct,  TNorm::EinsteinProduct,  TNorm::HamacherProduct,
                          TNorm::NilpotentMinimum};
  const SNorm snorms[] = {SNorm::Maximum,          SNorm::AlgebraicSum,  SNorm::BoundedSum,
                          SNorm::DrasticSum,       SNorm::EinsteinSum,   SNorm::HamacherSum,
                          SNorm::NilpotentMaximum, SNorm::NormalizedSum, SNorm::UnboundedSum};
  for (int trial = 0; trial < 500; ++trial) {
    double a0 = unit(rng), a1 = unit(rng), b0 = unit(rng), b1 = unit(rng);
    if (a0 > a1) std::swap(a0, a1);
    if (b0 > b1) std::swap(b0, b1);
    // Include the corners 0 and 1, where the drastic and nilpotent norms jump.
    if (trial % 7 == 0) a1 = 1.0;
    if (trial % 11 == 0) b0 = 0.0;
    const Interval a{a0, a1};
    const Interval b{b0, b1};
    for (int k = 0; k <= 20; ++k) {
      const double x = std::min(a1, a0 + (a1 - a0) * k / 20);  // never past a1 by rounding
      for (Hedge h : hedges) REQUIRE(interval::hedge(h, a).contains(hedge(h, x)));
      for (int j = 0; j <= 20; ++j) {
        const double y = std::min(b1, b0 + (b1 - b0) * j / 20);
        for (TNorm t : tnorms) REQUIRE(interval::tnorm(t, a, b).contains(tnorm(t, x, y)));
        for (SNorm s : snorms) REQUIRE(interval::snorm(s, a, b).contains(snorm(s, x, y)));
      }
    }
  }
  // A degree that can make a hedge NaN bounds nothing.
  CHECK_FALSE(interval::hedge(Hedge::Somewhat, {-0.5, 0.5}).is_bounded());
  CHECK_FALSE(interval::hedge(Hedge::Seldom, {0.5, 1.5}).is_bounded());
  // Outside [0, 1] only the norms monotone on all of R^2 keep bounds.
  CHECK(interval::tnorm(TNorm::Minimum, {-1, 2}, {0, 1}).is_bounded());
  CHECK_FALSE(interval::tnorm(TNorm::AlgebraicProduct, {-1, 2}, {0, 1}).is_bounded());
  CHECK(interval::scale(-2.0, {0.25, 0.5}).lo == Approx(-1.0).margin(1e-9));
}
