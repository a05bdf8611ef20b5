// SPDX-License-Identifier: GPL-3.0-or-later
// The plant's equations of motion with fixed-size Eigen types (Drake style: a pure function of
// parameters, state, input and ground). Eq. 2-20 in the body frame; see docs/model.md.
#pragma once

#include <Eigen/Core>

#include "vehicle/model.hpp"

namespace fuzzynav::vehicle {

// [X, Y, yaw, u, v, r, omega_right, omega_left, caster_front, caster_rear]
using StateVector = Eigen::Matrix<double, kStateSize, 1>;

StateVector to_vector(const State& state);
State to_state(const StateVector& vector);

// d(state)/dt. Pure: no allocation, no exception, no hidden state.
StateVector derivatives(const Params& params, const State& state, const Input& input, const Ground& ground);
StateVector derivatives(const Params& params, const StateVector& state, const Input& input,
                        const Ground& ground);

}  // namespace fuzzynav::vehicle
