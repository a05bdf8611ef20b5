// SPDX-License-Identifier: GPL-3.0-or-later
// Vehicle parameters: the paper's Table A1 (RobuLab-10) plus what the model needs that the
// table leaves out (load split, wheel inertia, servo, footprint, impacts). SI units inside the
// program; the vehicle file states each value with its unit (vehicle/params_json.hpp).
// docs/model.md explains every value that is not in Table A1 and why it was chosen.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace fuzzynav::vehicle {

// Magic-formula coefficients of eq. 19: f(u) = D sin(C atan(B u - E (B u - atan(B u)))).
// D is the peak at the nominal load and nominal friction; the model scales it with the ground's
// mu and the wheel's vertical load. B is per unit of the formula's input (percent of slip ratio
// for Fx, degrees of slip angle for Fy and M_alpha: the only reading under which Table A1's
// numbers are physical, see docs/model.md).
struct MagicFormula {
  double B = 0.0;
  double C = 0.0;
  double D = 0.0;  // N for forces, N m for the aligning torque
  double E = 0.0;
};

enum class Integrator { rk4, semi_implicit_euler };

std::string_view name_of(Integrator integrator);  // "rk4", "semi-implicit-euler"
// Parses "rk4" / "semi-implicit-euler"; returns false for anything else.
bool parse_integrator(std::string_view text, Integrator& integrator);

// The robot's outline seen from above: a rectangle in the body frame (x forward, y left),
// given by its extent from the mass centre.
struct Footprint {
  double front = 0.26;       // m, mass centre to front edge
  double rear = 0.28;        // m, mass centre to rear edge
  double half_width = 0.21;  // m, mass centre to each side
};

struct Params {
  // Geometry (Table A1 and Fig. 1).
  double wheel_radius = 0.05;            // r_t, m
  double track = 0.360;                  // b, m (lever arm of a wheel's traction is b/2)
  double axle_offset = 0.0;              // l_x, m (powered axle ahead of the mass centre)
  double front_caster_distance = 0.215;  // l_f, m (front caster pivot ahead of the mass centre)
  double rear_caster_distance = 0.235;   // l_r, m (rear caster pivot behind the mass centre)
  double caster_trail = 0.03;            // m, pivot to caster contact (not in Table A1)
  double mass_centre_height = 0.15;      // m, for the load transfer on a slope (not in Table A1)
  Footprint footprint{};

  // Inertia (Table A1), plus the wheel's own (not in Table A1).
  double mass = 20.0;           // m, kg
  double yaw_inertia = 0.6042;  // I_z, kg m^2
  double wheel_inertia = 0.01;  // kg m^2, wheel + motor rotor through the gearbox, per wheel
  double gravity = 9.81;        // g, m/s^2

  // Resistance (Table A1, eq. 14).
  double drag_x = 1.36;              // K_x, N s^2/m^2
  double drag_y = 1.50;              // K_y, N s^2/m^2
  double rolling_resistance = 0.02;  // f_ri, the vehicle's own tires on the nominal floor

  // Vertical load split (not in Table A1): share of the weight on the powered axle on level
  // ground. 0.528 makes mu * F_z equal Table A1's D = 38.84 N at mu = 0.75 (PAPER-NOTES).
  double powered_axle_load_share = 0.528;

  // Tires (Table A1, eq. 19). E read as x 10^-5; D3 read in N mm (docs/model.md).
  MagicFormula longitudinal{0.0985, 1.65, 38.84, -7.4617e-5};  // j = 1, input: slip ratio in percent
  MagicFormula lateral{0.1884, 1.30, 38.84, -2.8556e-5};       // j = 2, input: slip angle in degrees
  MagicFormula aligning{0.4966, 2.40, 0.012, -0.1006e-5};      // j = 3, input: slip angle in degrees
  double nominal_friction = 0.75;                              // mu at which D was measured
  double nominal_load = 51.79;       // N, F_z at which D was measured (38.84 / 0.75)
  double slip_velocity_floor = 0.2;  // m/s, v_eps of the regularised slip (docs/model.md)

  // Wheel drive (eq. 20): speed servo with load feedback, first order, torque limited.
  double servo_time_constant = 0.05;  // s
  double motor_torque_limit = 3.0;    // N m per wheel (0 = motors off, wheels roll free)

  // Impacts (eq. 15-17).
  double body_friction = 0.75;                   // mu_s, robot body against obstacles
  double restitution = 0.3;                      // normal velocity ratio after/before an impact
  double restitution_velocity_threshold = 0.05;  // m/s, slower impacts are treated as plastic
  double penetration_tolerance = 0.001;          // m, remaining penetration after correction

  // Integration.
  Integrator integrator = Integrator::semi_implicit_euler;  // 1st order, 4x cheaper than RK4 (docs/model.md)
  double time_step = 0.001;                                 // s
};

// Table A1 with the readings above (identical to scenarios/vehicles/robulab10.json).
Params table_a1();

// A physically impossible value: `path` is its JSON pointer in the vehicle file
// (e.g. "/inertia/mass"), `message` says what is wrong.
struct ParamError {
  std::string path;
  std::string message;
};
// Every physically impossible value (empty when the parameters are usable).
std::vector<ParamError> validate(const Params& params);

// Vertical load of each powered wheel at rest on level ground (N).
double static_powered_wheel_load(const Params& params);

}  // namespace fuzzynav::vehicle
