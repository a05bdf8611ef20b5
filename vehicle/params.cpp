// SPDX-License-Identifier: GPL-3.0-or-later
#include "vehicle/params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <utility>

namespace fuzzynav::vehicle {

Params table_a1() { return Params{}; }

double static_powered_wheel_load(const Params& p) {
  return 0.5 * p.powered_axle_load_share * p.mass * p.gravity;
}

namespace {

// Checks with the value's SI unit in every message ("must be in (0, 0.1] s, got 1e+06 s"): the
// file may give the value in another unit (ms), the message says what the program compared.
struct Checker {
  std::vector<ParamError>& errors;
  bool finite(const std::string& path, double value) {
    if (std::isfinite(value)) return true;
    errors.push_back({path, "must be a finite number"});
    return false;
  }
  void positive(const std::string& path, double value, std::string_view unit = {}) {
    if (finite(path, value) && !(value > 0.0))
      errors.push_back({path, "must be > 0" + suffix(unit) + ", got " + text(value) + suffix(unit)});
  }
  void non_negative(const std::string& path, double value, std::string_view unit = {}) {
    if (finite(path, value) && !(value >= 0.0))
      errors.push_back({path, "must be >= 0" + suffix(unit) + ", got " + text(value) + suffix(unit)});
  }
  void within(const std::string& path, double value, double low, double high, bool low_open,
              std::string_view unit = {}) {
    if (!finite(path, value)) return;
    const bool ok = (low_open ? value > low : value >= low) && value <= high;
    if (!ok)
      errors.push_back({path, "must be in " + std::string(low_open ? "(" : "[") + text(low) + ", " +
                                  text(high) + "]" + suffix(unit) + ", got " + text(value) + suffix(unit)});
  }
  // A value that is valid but not physical for a wheeled robot (docs/model.md, "Plausible
  // values"): an inertia of 1e-12 kg m^2 gives path lengths of 1e217 m, not an error message.
  void plausible(const std::string& path, double value, double low, double high, std::string_view unit,
                 const std::string& why = {}) {
    if (!std::isfinite(value) || (value >= low && value <= high)) return;
    errors.push_back({path, "is not plausible for a wheeled robot: " + text(value) + suffix(unit) +
                                " is outside [" + text(low) + ", " + text(high) + "]" + suffix(unit) +
                                (why.empty() ? std::string() : " (" + why + ")") + "; docs/model.md"});
  }
  void formula(const std::string& path, const MagicFormula& mf, std::string_view d_unit) {
    positive(path + "/B", mf.B);
    within(path + "/C", mf.C, 0.0, 2.0, true);  // C > 2 would flip the force's sign past the peak
    positive(path + "/D", mf.D, d_unit);
    if (finite(path + "/E", mf.E) && !(mf.E < 1.0))
      errors.push_back({path + "/E", "must be < 1 (the curve must rise to its peak), got " + text(mf.E)});
    // B is per percent of slip or per degree (Table A1's units); the paper's own values read
    // literally are 100 times smaller than read in percent, and both are plausible.
    plausible(path + "/B", mf.B, 1e-6, 1e3, "");
    plausible(path + "/E", mf.E, -1e3, 1.0, "");
  }
  static std::string suffix(std::string_view unit) {
    return unit.empty() ? std::string() : " " + std::string(unit);
  }
  static std::string text(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", value);
    return buffer;
  }
};
}  // namespace

std::vector<ParamError> validate(const Params& p) {
  std::vector<ParamError> errors;
  Checker check{errors};
  check.positive("/geometry/wheel_radius", p.wheel_radius, "m");
  check.positive("/geometry/track", p.track, "m");
  check.finite("/geometry/axle_offset", p.axle_offset);
  check.positive("/geometry/front_caster_distance", p.front_caster_distance, "m");
  check.positive("/geometry/rear_caster_distance", p.rear_caster_distance, "m");
  check.positive("/geometry/caster_trail", p.caster_trail, "m");
  check.non_negative("/geometry/mass_centre_height", p.mass_centre_height, "m");
  check.positive("/geometry/footprint/front", p.footprint.front, "m");
  check.positive("/geometry/footprint/rear", p.footprint.rear, "m");
  check.positive("/geometry/footprint/half_width", p.footprint.half_width, "m");
  check.positive("/inertia/mass", p.mass, "kg");
  check.positive("/inertia/yaw_inertia", p.yaw_inertia, "kg m^2");
  check.positive("/inertia/wheel_inertia", p.wheel_inertia, "kg m^2");
  check.positive("/inertia/gravity", p.gravity, "m/s^2");
  check.non_negative("/resistance/drag_x", p.drag_x, "N s^2/m^2");
  check.non_negative("/resistance/drag_y", p.drag_y, "N s^2/m^2");
  check.within("/resistance/rolling_resistance", p.rolling_resistance, 0.0, 1.0, false);
  check.within("/load/powered_axle_share", p.powered_axle_load_share, 0.0, 1.0, true);
  check.formula("/tire/longitudinal", p.longitudinal, "N");
  check.formula("/tire/lateral", p.lateral, "N");
  check.formula("/tire/aligning", p.aligning, "N m");
  // The aligning torque's C may exceed 2 (its curve does turn over at large slip angles).
  errors.erase(std::remove_if(errors.begin(), errors.end(),
                              [&](const ParamError& e) {
                                return e.path == "/tire/aligning/C" && p.aligning.C > 0.0 &&
                                       std::isfinite(p.aligning.C);
                              }),
               errors.end());
  check.positive("/tire/nominal_friction", p.nominal_friction);
  check.positive("/tire/nominal_load", p.nominal_load, "N");
  check.positive("/tire/slip_velocity_floor", p.slip_velocity_floor, "m/s");
  check.positive("/drive/servo_time_constant", p.servo_time_constant, "s");
  check.non_negative("/drive/motor_torque_limit", p.motor_torque_limit, "N m");
  check.non_negative("/impact/body_friction", p.body_friction);
  check.within("/impact/restitution", p.restitution, 0.0, 1.0, false);
  check.non_negative("/impact/restitution_velocity_threshold", p.restitution_velocity_threshold, "m/s");
  check.positive("/impact/penetration_tolerance", p.penetration_tolerance, "m");
  check.within("/integration/time_step", p.time_step, 0.0, 0.1, true, "s");
  if (!errors.empty()) return errors;

  // Plausible values for a wheeled robot, from a toy to a small car (docs/model.md, "Plausible
  // values"): wide enough for any real platform, narrow enough that the model's numbers stay
  // physical.
  check.plausible("/geometry/wheel_radius", p.wheel_radius, 0.002, 2.0, "m");
  check.plausible("/geometry/track", p.track, 0.01, 10.0, "m");
  check.plausible("/geometry/axle_offset", p.axle_offset, -5.0, 5.0, "m");
  check.plausible("/geometry/front_caster_distance", p.front_caster_distance, 0.0, 10.0, "m");
  check.plausible("/geometry/rear_caster_distance", p.rear_caster_distance, 0.0, 10.0, "m");
  check.plausible("/geometry/caster_trail", p.caster_trail, 0.0, 1.0, "m");
  check.plausible("/geometry/mass_centre_height", p.mass_centre_height, 0.0, 5.0, "m");
  for (const auto& [name, extent] :
       {std::pair{"front", p.footprint.front}, std::pair{"rear", p.footprint.rear},
        std::pair{"half_width", p.footprint.half_width}})
    check.plausible(std::string("/geometry/footprint/") + name, extent, 0.005, 10.0, "m");
  check.plausible("/inertia/mass", p.mass, 0.01, 10000.0, "kg");
  check.plausible("/inertia/gravity", p.gravity, 0.1, 100.0, "m/s^2");
  // Inertias relative to the body: the yaw radius of gyration sqrt(I_z / m) of mass inside the
  // footprint is at most its corner distance R (a uniform box gives R / sqrt(3)); 1 % of R is
  // far below any real vehicle. The wheel inertia (rotor through the gearbox) is compared with
  // the translational inertia it drives, m r^2.
  const double corner = std::sqrt(std::pow(std::max(p.footprint.front, p.footprint.rear), 2) +
                                  p.footprint.half_width * p.footprint.half_width);
  check.plausible(
      "/inertia/yaw_inertia", p.yaw_inertia, p.mass * std::pow(0.01 * corner, 2), p.mass * corner * corner,
      "kg m^2",
      "the radius of gyration sqrt(I_z / m) must be between 1 % and 100 % of the footprint's corner "
      "distance, " +
          Checker::text(corner) + " m");
  const double m_r2 = p.mass * p.wheel_radius * p.wheel_radius;
  check.plausible("/inertia/wheel_inertia", p.wheel_inertia, 1e-6 * m_r2, 10.0 * m_r2, "kg m^2",
                  "between 1e-6 and 10 times m r^2 = " + Checker::text(m_r2) + " kg m^2");
  check.plausible("/resistance/drag_x", p.drag_x, 0.0, 1000.0, "N s^2/m^2");
  check.plausible("/resistance/drag_y", p.drag_y, 0.0, 1000.0, "N s^2/m^2");
  const double wheel_load = static_powered_wheel_load(p);
  check.plausible(
      "/tire/nominal_load", p.nominal_load, 0.01 * wheel_load, 100.0 * wheel_load, "N",
      "between 1 % and 100 times the static load of a powered wheel, " + Checker::text(wheel_load) + " N");
  check.plausible("/tire/nominal_friction", p.nominal_friction, 0.01, 5.0, "");
  for (const auto& [path, formula] :
       {std::pair{"/tire/longitudinal/D", &p.longitudinal}, std::pair{"/tire/lateral/D", &p.lateral}})
    check.plausible(path, formula->D, 0.01 * p.nominal_load, 5.0 * p.nominal_load, "N",
                    "the peak force at the nominal load must be between 1 % and 5 times that load, " +
                        Checker::text(p.nominal_load) + " N");
  check.plausible("/tire/slip_velocity_floor", p.slip_velocity_floor, 1e-4, 10.0, "m/s");
  check.plausible("/drive/servo_time_constant", p.servo_time_constant, 1e-4, 10.0, "s");
  check.plausible("/drive/motor_torque_limit", p.motor_torque_limit, 0.0, 1e5, "N m");
  check.plausible("/impact/body_friction", p.body_friction, 0.0, 5.0, "");
  check.plausible("/impact/restitution_velocity_threshold", p.restitution_velocity_threshold, 0.0, 10.0,
                  "m/s");
  check.plausible("/impact/penetration_tolerance", p.penetration_tolerance, 1e-6, 0.1, "m");
  return errors;
}

}  // namespace fuzzynav::vehicle
