// SPDX-License-Identifier: GPL-3.0-or-later
// Impacts of the robot body with an obstacle (eq. 15-17, made physically consistent: see
// docs/model.md). The world finds the contact; this applies the impulse response.
#pragma once

#include "vehicle/model.hpp"

namespace fuzzynav::vehicle {

struct Contact {
  Vec2 point;          // world point of contact (on the robot's outline), m
  Vec2 normal;         // unit normal pointing out of the obstacle, into the robot
  double depth = 0.0;  // penetration along the normal, m (>= 0)
};

struct ImpactResult {
  bool impulse_applied = false;      // false when the contact point was not approaching
  bool sliding = false;              // Coulomb limit reached: the contact slid along the obstacle
  double normal_impulse = 0.0;       // N s, >= 0
  double tangential_impulse = 0.0;   // N s, along (-normal.y, normal.x)
  double position_correction = 0.0;  // m, how far the mass centre was moved along the normal
};

// Applies a normal impulse with restitution (params.restitution; plastic below
// params.restitution_velocity_threshold), a Coulomb tangential impulse limited by
// params.body_friction * normal impulse, and the resulting moment about the mass centre; then
// moves the robot out along the normal so that at most params.penetration_tolerance / 2 of
// the penetration remains. The wheel speeds are not changed (the tire forces are finite and do
// no work during an instantaneous impulse). Allocates nothing, throws nothing.
ImpactResult apply_impact(const Params& params, State& state, const Contact& contact);

}  // namespace fuzzynav::vehicle
