// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/random.hpp"

using fuzzynav::sim::Random;

TEST_CASE("the generator is determined by its seed", "[random]") {
  Random a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    CHECK(x == b.next());
    differs = differs || x != c.next();
  }
  CHECK(differs);
}

TEST_CASE("uniform and normal deviates have the right moments", "[random]") {
  Random random(1);
  const int n = 200000;
  double sum = 0, sum2 = 0, usum = 0;
  double umin = 1, umax = 0;
  for (int i = 0; i < n; ++i) {
    const double u = random.uniform();
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    usum += u;
    const double z = random.normal();
    sum += z;
    sum2 += z * z;
  }
  CHECK(umin >= 0.0);
  CHECK(umax < 1.0);
  // Tolerances: 5 standard errors. Uniform mean: sd 1/sqrt(12 n); normal mean: 1/sqrt(n);
  // normal variance: sqrt(2/n).
  CHECK(std::abs(usum / n - 0.5) < 5 / std::sqrt(12.0 * n));
  CHECK(std::abs(sum / n) < 5 / std::sqrt(double(n)));
  CHECK(std::abs(sum2 / n - 1.0) < 5 * std::sqrt(2.0 / n));
  CHECK(Random(3).normal(0.0) == 0.0);
}
