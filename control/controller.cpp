// SPDX-License-Identifier: GPL-3.0-or-later
#include "control/controller.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "control/dynamic_controller.hpp"
#include "control/kinematic_controller.hpp"

namespace fuzzynav::control {
namespace {
constexpr std::array<std::string_view, 2> kNames = {"kinematic", "dynamic"};
}

std::span<const std::string_view> controller_names() { return kNames; }

Measurement measure(const vehicle::State& s, double time, double true_mu, bool in_contact) {
  Measurement m;
  m.time = time;
  m.x = s.x;
  m.y = s.y;
  m.yaw = s.yaw;
  m.u = s.u;
  m.v = s.v;
  m.r = s.r;
  m.omega_right = s.omega_right;
  m.omega_left = s.omega_left;
  m.true_mu = true_mu;
  m.in_contact = in_contact;
  return m;
}

std::unique_ptr<Controller> make_controller(std::string_view name, const vehicle::Params& params,
                                            const ControllerOptions& options) {
  if (name == "kinematic") return std::make_unique<KinematicController>(params, options);
  if (name == "dynamic") return std::make_unique<DynamicController>(params, options);
  std::string valid;
  for (std::string_view n : kNames) valid += (valid.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown controller '" + std::string(name) + "'; valid: " + valid);
}

}  // namespace fuzzynav::control
