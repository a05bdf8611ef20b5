// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include "control/gains.hpp"

using namespace fuzzynav::control;

TEST_CASE("pole placement at 3 Hz, damping 1 reproduces Table A1's gains", "[gains]") {
  const PdGains gains = pole_placement(3.0, 1.0);
  // Table A1 prints 4 decimals: agree to half a unit of the last printed digit.
  CHECK(gains.kp == Approx(355.3058).margin(5e-5));
  CHECK(gains.kd == Approx(37.6991).margin(5e-5));
}
