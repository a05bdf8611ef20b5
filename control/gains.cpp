// SPDX-License-Identifier: GPL-3.0-or-later
#include "control/gains.hpp"

#include <numbers>

namespace fuzzynav::control {

PdGains pole_placement(double frequency_hz, double damping_ratio) {
  const double omega = 2.0 * std::numbers::pi * frequency_hz;
  return {omega * omega, 2.0 * damping_ratio * omega};
}

}  // namespace fuzzynav::control
