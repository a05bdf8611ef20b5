// SPDX-License-Identifier: GPL-3.0-or-later
// The RobuLab-10 plant (eq. 2-20). Every equation is listed with its number in docs/model.md.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "vehicle/dynamics.hpp"
#include "vehicle/tire.hpp"

namespace fuzzynav::vehicle {
namespace {

struct Rates {
  double x, y, yaw, u, v, r, omega_right, omega_left, caster_front, caster_rear;
};

// Sines and cosines of the caster headings, computed once per evaluation.
struct CasterAngles {
  double cos_h[2];
  double sin_h[2];
};
CasterAngles caster_angles(const State& s) {
  CasterAngles a;
  const double headings[2] = {s.caster_front, s.caster_rear};
  for (int i = 0; i < 2; ++i) {
    a.cos_h[i] = std::cos(headings[i]);
    a.sin_h[i] = std::sin(headings[i]);
  }
  return a;
}

// Position-like rates (eq. 11 for the pose, the trailing-caster kinematics for the headings)
// from the velocities in `s`; split out so semi-implicit Euler can use the updated velocities.
void position_rates(const Params& p, const State& s, double cos_yaw, double sin_yaw, const CasterAngles& a,
                    Rates& d) {
  d.x = s.u * cos_yaw - s.v * sin_yaw;
  d.y = s.u * sin_yaw + s.v * cos_yaw;
  d.yaw = s.r;
  const double pivots[2] = {p.front_caster_distance, -p.rear_caster_distance};
  double* rates[2] = {&d.caster_front, &d.caster_rear};
  for (int i = 0; i < 2; ++i) {
    const double pivot_vx = s.u;
    const double pivot_vy = s.v + s.r * pivots[i];
    const double across = -a.sin_h[i] * pivot_vx + a.cos_h[i] * pivot_vy;
    // A trailing caster's contact does not slip sideways: the heading turns (in the world) at
    // across / trail; relative to the body, minus the yaw rate.
    *rates[i] = across / p.caster_trail - s.r;
  }
}

// The model proper. Fills `d` (all rates) and, when asked, `out`.
template <bool kWithOutputs>
void compute(const Params& p, const State& s, const Input& in, const Ground& g, Rates& d, Outputs* out) {
  const double cos_yaw = std::cos(s.yaw);
  const double sin_yaw = std::sin(s.yaw);
  const CasterAngles angles = caster_angles(s);
  position_rates(p, s, cos_yaw, sin_yaw, angles, d);

  // Gravity on the floor plane (eq. 13's m g sin(gamma) terms), turned into the body frame.
  const double sin_slope_x = g.slope_x == 0.0 ? 0.0 : std::sin(g.slope_x);
  const double sin_slope_y = g.slope_y == 0.0 ? 0.0 : std::sin(g.slope_y);
  const double sin_gamma_x = sin_slope_x * cos_yaw + sin_slope_y * sin_yaw;   // floor rises ahead
  const double sin_gamma_y = -sin_slope_x * sin_yaw + sin_slope_y * cos_yaw;  // floor rises to the left
  const double weight = p.mass * p.gravity;
  const double normal =
      weight * std::sqrt(std::max(0.0, 1.0 - sin_slope_x * sin_slope_x - sin_slope_y * sin_slope_y));
  const double gravity_x = -weight * sin_gamma_x;
  const double gravity_y = -weight * sin_gamma_y;

  // Vertical loads: a fixed share on the powered axle; the lateral slope's roll moment goes to
  // the powered wheels (the casters sit on the centre line), the longitudinal slope's pitch
  // moment to the casters (the powered axle is at l_x from the mass centre).
  const double powered_load = p.powered_axle_load_share * normal;
  const double caster_load = normal - powered_load;
  const double roll_transfer = weight * sin_gamma_y * p.mass_centre_height / p.track;
  const double wheel_load[2] = {std::max(0.0, 0.5 * powered_load + roll_transfer),
                                std::max(0.0, 0.5 * powered_load - roll_transfer)};
  const double caster_span = p.front_caster_distance + p.rear_caster_distance;
  const double front_load =
      std::clamp((caster_load * p.rear_caster_distance - weight * sin_gamma_x * p.mass_centre_height -
                  p.axle_offset * powered_load) /
                     caster_span,
                 0.0, caster_load);
  const double caster_loads[2] = {front_load, caster_load - front_load};

  const double floor = p.slip_velocity_floor;
  double force_x = 0.0, force_y = 0.0, moment = 0.0;

  // Powered wheels: kinematics (eq. 6-7), slip (eq. 4-5), magic formula (eq. 19) with D scaled
  // by mu and load, friction ellipse, rolling resistance (eq. 14), servo and eq. 20.
  const double wheel_y[2] = {-0.5 * p.track, 0.5 * p.track};
  const double omega[2] = {s.omega_right, s.omega_left};
  const double omega_command[2] = {in.omega_right, in.omega_left};
  double* omega_rate[2] = {&d.omega_right, &d.omega_left};
  for (int i = 0; i < 2; ++i) {
    const double vx = s.u - s.r * wheel_y[i];
    const double vy = s.v + s.r * p.axle_offset;
    const double surface = p.wheel_radius * omega[i];
    const double slip = slip_ratio(surface, vx, floor);
    const double alpha = slip_angle(vx, vy, floor);
    const double alpha_degrees = alpha * kDegreesPerRadian;
    const double scale = load_friction_scale(p, g.mu, wheel_load[i]);
    const double fx_pure = scale * magic_formula(p.longitudinal, kPercent * slip);
    const double fy_pure = scale * magic_formula(p.lateral, alpha_degrees);
    const double peak_x = scale * p.longitudinal.D;
    const double peak_y = scale * p.lateral.D;
    double ellipse = 1.0;
    if (peak_x > 0.0 && peak_y > 0.0) {
      const double usage = (fx_pure / peak_x) * (fx_pure / peak_x) + (fy_pure / peak_y) * (fy_pure / peak_y);
      if (usage > 1.0) ellipse = 1.0 / std::sqrt(usage);
    } else {
      ellipse = 0.0;
    }
    const double fx = ellipse * fx_pure;
    const double fy = ellipse * fy_pure;
    // Aligning torque: the lateral force acts behind the contact centre, turning the wheel
    // towards its velocity (M = -t Fy).
    const double mz = -ellipse * scale * magic_formula(p.aligning, alpha_degrees);
    const double rolling = -g.rolling_resistance * wheel_load[i] * smooth_sign(vx / floor);

    // Speed servo with tire-torque feedback (eq. 20): a first-order response of time constant
    // T_s while the motor torque stays within its limit.
    const double torque_demand =
        fx * p.wheel_radius + p.wheel_inertia * (omega_command[i] - omega[i]) / p.servo_time_constant;
    const double torque = std::clamp(torque_demand, -p.motor_torque_limit, p.motor_torque_limit);
    *omega_rate[i] = (torque - fx * p.wheel_radius) / p.wheel_inertia;

    force_x += fx + rolling;
    force_y += fy;
    moment += p.axle_offset * fy - wheel_y[i] * (fx + rolling) + mz;  // eq. 10 with b/2 lever arms
    if constexpr (kWithOutputs) {
      WheelQuantities& w = out->wheels[i];
      w.slip_ratio = slip;
      w.slip_angle = alpha;
      w.fx = fx;
      w.fy = fy;
      w.fz = wheel_load[i];
      w.aligning_torque = mz;
      w.rolling_force = rolling;
      w.motor_torque = torque;
      w.torque_saturated = torque != torque_demand;
    }
  }

  // Casters: massless and freely swivelling, so their contact force points along their heading
  // (moment balance about the pivot); only rolling resistance, whose body-y part is the
  // caster's lateral force while it is misaligned with the body axis.
  const double pivots[2] = {p.front_caster_distance, -p.rear_caster_distance};
  for (int i = 0; i < 2; ++i) {
    const double pivot_vx = s.u;
    const double pivot_vy = s.v + s.r * pivots[i];
    const double cos_h = angles.cos_h[i];
    const double sin_h = angles.sin_h[i];
    const double along = cos_h * pivot_vx + sin_h * pivot_vy;
    const double rolling = -g.rolling_resistance * caster_loads[i] * smooth_sign(along / floor);
    const double fx = rolling * cos_h;
    const double fy = rolling * sin_h;
    force_x += fx;
    force_y += fy;
    moment += pivots[i] * fy;  // the trail cancels: the force's line passes through the pivot
    if constexpr (kWithOutputs) {
      out->casters[i] = {caster_loads[i], fx, fy};
    }
  }

  // Air drag with its sign (eq. 14 corrected) and gravity.
  const double drag_x = -p.drag_x * s.u * std::abs(s.u);
  const double drag_y = -p.drag_y * s.v * std::abs(s.v);
  force_x += drag_x + gravity_x;
  force_y += drag_y + gravity_y;

  // Newton-Euler in the body frame (eq. 8, 12, 13 with the Coriolis terms of a rotating frame).
  d.u = force_x / p.mass + s.v * s.r;
  d.v = force_y / p.mass - s.u * s.r;
  d.r = moment / p.yaw_inertia;

  if constexpr (kWithOutputs) {
    out->drag_x = drag_x;
    out->drag_y = drag_y;
    out->gravity_x = gravity_x;
    out->gravity_y = gravity_y;
    out->force_x = force_x;
    out->force_y = force_y;
    out->moment_z = moment;
    out->u_dot = d.u;
    out->v_dot = d.v;
    out->r_dot = d.r;
  }
}

StateVector rates_to_vector(const Rates& d) {
  StateVector v;
  v << d.x, d.y, d.yaw, d.u, d.v, d.r, d.omega_right, d.omega_left, d.caster_front, d.caster_rear;
  return v;
}

double wrap_angle(double angle) {
  // [-pi, pi): casters may flip round when the robot reverses.
  return angle - 2.0 * std::numbers::pi * std::floor((angle + std::numbers::pi) / (2.0 * std::numbers::pi));
}

}  // namespace

std::string_view name_of(Integrator integrator) {
  return integrator == Integrator::rk4 ? "rk4" : "semi-implicit-euler";
}

bool parse_integrator(std::string_view text, Integrator& integrator) {
  if (text == "rk4") {
    integrator = Integrator::rk4;
    return true;
  }
  if (text == "semi-implicit-euler") {
    integrator = Integrator::semi_implicit_euler;
    return true;
  }
  return false;
}

Ground nominal_ground(const Params& params) {
  return Ground{params.nominal_friction, params.rolling_resistance, 0.0, 0.0};
}

Ground tilted_plane(double mu, double rolling_resistance, double slope, double uphill_direction) {
  const double s = std::sin(slope);
  return Ground{mu, rolling_resistance, std::asin(s * std::cos(uphill_direction)),
                std::asin(s * std::sin(uphill_direction))};
}

StateVector to_vector(const State& s) {
  StateVector v;
  v << s.x, s.y, s.yaw, s.u, s.v, s.r, s.omega_right, s.omega_left, s.caster_front, s.caster_rear;
  return v;
}

State to_state(const StateVector& v) {
  return State{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
}

StateVector derivatives(const Params& params, const State& state, const Input& input, const Ground& ground) {
  Rates d{};
  compute<false>(params, state, input, ground, d, nullptr);
  return rates_to_vector(d);
}

StateVector derivatives(const Params& params, const StateVector& state, const Input& input,
                        const Ground& ground) {
  return derivatives(params, to_state(state), input, ground);
}

Outputs evaluate(const Params& params, const State& state, const Input& input, const Ground& ground) {
  Outputs out;
  Rates d{};
  compute<true>(params, state, input, ground, d, &out);
  return out;
}

bool is_finite(const State& s) {
  return std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.yaw) && std::isfinite(s.u) &&
         std::isfinite(s.v) && std::isfinite(s.r) && std::isfinite(s.omega_right) &&
         std::isfinite(s.omega_left) && std::isfinite(s.caster_front) && std::isfinite(s.caster_rear);
}

const char* beyond_physical_bounds(const Params& p, const State& s) {
  if (!(std::abs(s.u) <= kMaxPlausibleSpeed)) return "u";
  if (!(std::abs(s.v) <= kMaxPlausibleSpeed)) return "v";
  if (!(std::abs(s.r) <= kMaxPlausibleYawRate)) return "r";
  if (!(std::abs(s.omega_right) * p.wheel_radius <= kMaxPlausibleRimSpeed)) return "omega_right";
  if (!(std::abs(s.omega_left) * p.wheel_radius <= kMaxPlausibleRimSpeed)) return "omega_left";
  return nullptr;
}

StepStatus step(const Params& p, State& state, const Input& input, const Ground& ground, double dt,
                Integrator integrator) {
  if (!std::isfinite(input.omega_right) || !std::isfinite(input.omega_left) || !std::isfinite(dt) ||
      !(dt > 0.0))
    return StepStatus::non_finite;
  State next;
  if (integrator == Integrator::rk4) {
    const StateVector x0 = to_vector(state);
    const StateVector k1 = derivatives(p, state, input, ground);
    const StateVector k2 = derivatives(p, to_state(x0 + 0.5 * dt * k1), input, ground);
    const StateVector k3 = derivatives(p, to_state(x0 + 0.5 * dt * k2), input, ground);
    const StateVector k4 = derivatives(p, to_state(x0 + dt * k3), input, ground);
    next = to_state(x0 + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
  } else {
    // Semi-implicit (symplectic) Euler: velocities first, then positions from the new velocities.
    Rates d{};
    compute<false>(p, state, input, ground, d, nullptr);
    next = state;
    next.u += dt * d.u;
    next.v += dt * d.v;
    next.r += dt * d.r;
    next.omega_right += dt * d.omega_right;
    next.omega_left += dt * d.omega_left;
    Rates q{};
    position_rates(p, next, std::cos(state.yaw), std::sin(state.yaw), caster_angles(state), q);
    next.x += dt * q.x;
    next.y += dt * q.y;
    next.yaw += dt * q.yaw;
    next.caster_front += dt * q.caster_front;
    next.caster_rear += dt * q.caster_rear;
  }
  next.caster_front = wrap_angle(next.caster_front);
  next.caster_rear = wrap_angle(next.caster_rear);
  if (!is_finite(next)) return StepStatus::non_finite;
  state = next;
  return StepStatus::ok;
}

double kinetic_energy(const Params& p, const State& s) {
  return 0.5 * p.mass * (s.u * s.u + s.v * s.v) + 0.5 * p.yaw_inertia * s.r * s.r +
         0.5 * p.wheel_inertia * (s.omega_right * s.omega_right + s.omega_left * s.omega_left);
}

double potential_energy(const Params& p, const State& s, const Ground& g) {
  return p.mass * p.gravity * (s.x * std::sin(g.slope_x) + s.y * std::sin(g.slope_y));
}

Vec2 body_point_velocity(const State& s, Vec2 point) { return {s.u - s.r * point.y, s.v + s.r * point.x}; }

std::array<Vec2, 4> footprint_corners(const Params& p, const State& s) {
  const Footprint& f = p.footprint;
  const Vec2 body[4] = {
      {f.front, -f.half_width}, {f.front, f.half_width}, {-f.rear, f.half_width}, {-f.rear, -f.half_width}};
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  std::array<Vec2, 4> world{};
  for (int i = 0; i < 4; ++i)
    world[i] = {s.x + c * body[i].x - sn * body[i].y, s.y + sn * body[i].x + c * body[i].y};
  return world;
}

}  // namespace fuzzynav::vehicle
