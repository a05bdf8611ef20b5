// SPDX-License-Identifier: GPL-3.0-or-later
// A program outside the project that uses the installed library.
#include <cstdio>

#include <control/gains.hpp>
#include <fuzzy_engine/names.hpp>

int main() {
  const auto gains = fuzzynav::control::pole_placement(3.0, 1.0);
  std::printf("kp=%.4f kd=%.4f tnorms=%zu\n", gains.kp, gains.kd, fuzzynav::fuzzy::tnorm_names().size());
  return 0;
}
