// SPDX-License-Identifier: GPL-3.0-or-later
#include "vehicle/impact.hpp"

#include <cmath>

namespace fuzzynav::vehicle {

ImpactResult apply_impact(const Params& p, State& state, const Contact& contact) {
  ImpactResult result;
  const double length = std::hypot(contact.normal.x, contact.normal.y);
  if (!(length > 0.0) || !std::isfinite(length) || !std::isfinite(contact.point.x) ||
      !std::isfinite(contact.point.y) || !std::isfinite(contact.depth))
    return result;
  const Vec2 n{contact.normal.x / length, contact.normal.y / length};
  const Vec2 t{-n.y, n.x};

  // World-frame velocity of the mass centre and of the robot's material point at the contact.
  const double c = std::cos(state.yaw), s = std::sin(state.yaw);
  double vx = c * state.u - s * state.v;
  double vy = s * state.u + c * state.v;
  const Vec2 arm{contact.point.x - state.x, contact.point.y - state.y};
  const double point_vx = vx - state.r * arm.y;
  const double point_vy = vy + state.r * arm.x;
  const double v_normal = point_vx * n.x + point_vy * n.y;
  const double v_tangent = point_vx * t.x + point_vy * t.y;

  if (v_normal < 0.0) {
    // Impulse J = Jn n + Jt t at the contact point changes the point's velocity by K J, with
    // K the planar rigid body's inverse effective mass in the (n, t) frame.
    const double arm_n = arm.x * n.y - arm.y * n.x;  // arm x n (z component)
    const double arm_t = arm.x * t.y - arm.y * t.x;
    const double k_nn = 1.0 / p.mass + arm_n * arm_n / p.yaw_inertia;
    const double k_tt = 1.0 / p.mass + arm_t * arm_t / p.yaw_inertia;
    const double k_nt = arm_n * arm_t / p.yaw_inertia;
    const double e = -v_normal > p.restitution_velocity_threshold ? p.restitution : 0.0;
    const double target_n = -(1.0 + e) * v_normal;  // Newton's restitution law (eq. 15)
    const double target_t = -v_tangent;             // sticking: the point stops sliding
    const double det = k_nn * k_tt - k_nt * k_nt;
    double jn = (k_tt * target_n - k_nt * target_t) / det;
    double jt = (k_nn * target_t - k_nt * target_n) / det;
    if (!(std::abs(jt) <= p.body_friction * jn) || !(jn >= 0.0)) {
      // Sliding: Coulomb's law (eq. 16) fixes |Jt| = mu_s Jn against the sliding direction.
      const double direction = jt >= 0.0 ? 1.0 : -1.0;
      const double denominator = k_nn + direction * p.body_friction * k_nt;
      if (denominator > 0.0) {
        jn = target_n / denominator;
        jt = direction * p.body_friction * jn;
      } else {
        jn = target_n / k_nn;  // friction would jam: drop it rather than invent energy
        jt = 0.0;
      }
      result.sliding = true;
    }
    const double impulse_x = jn * n.x + jt * t.x;
    const double impulse_y = jn * n.y + jt * t.y;
    vx += impulse_x / p.mass;
    vy += impulse_y / p.mass;
    state.u = c * vx + s * vy;
    state.v = -s * vx + c * vy;
    state.r +=
        (arm.x * impulse_y - arm.y * impulse_x) / p.yaw_inertia;  // eq. 17: moment about the mass centre
    result.impulse_applied = true;
    result.normal_impulse = jn;
    result.tangential_impulse = jt;
  }

  // Position correction: push the robot out so at most half the tolerance remains.
  const double keep = 0.5 * p.penetration_tolerance;
  if (contact.depth > keep) {
    const double shift = contact.depth - keep;
    state.x += shift * n.x;
    state.y += shift * n.y;
    result.position_correction = shift;
  }
  return result;
}

}  // namespace fuzzynav::vehicle
