// SPDX-License-Identifier: GPL-3.0-or-later
// PD gains by pole placement (paper, Appendix): omega = 2*pi*f, kp = omega^2, kd = 2*zeta*omega.
#pragma once

namespace fuzzynav::control {

struct PdGains {
  double kp = 0.0;  // 1/s^2 (applied to a pose error, scaled by the inertia in eq. 21)
  double kd = 0.0;  // 1/s
};

PdGains pole_placement(double frequency_hz, double damping_ratio);

}  // namespace fuzzynav::control
