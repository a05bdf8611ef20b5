// SPDX-License-Identifier: GPL-3.0-or-later
// Plane geometry shared by the world, the sensors and the reports: world frame x east, y north,
// angles counter-clockwise from +x (REP-103: x forward, y left, z up on the robot).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fuzzynav::sim {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  friend constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Vec2 operator-(Vec2 a) { return {-a.x, -a.y}; }
  friend constexpr Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
  friend constexpr Vec2 operator*(Vec2 a, double s) { return {s * a.x, s * a.y}; }
  friend constexpr bool operator==(Vec2 a, Vec2 b) = default;
};

constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double length(Vec2 a) { return std::hypot(a.x, a.y); }
constexpr Vec2 perpendicular(Vec2 a) { return {-a.y, a.x}; }  // rotated +90 degrees
inline Vec2 unit_vector(double angle) { return {std::cos(angle), std::sin(angle)}; }
inline Vec2 rotate(Vec2 a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}

// An axis-aligned box.
struct Bounds {
  Vec2 min;
  Vec2 max;
};

// A planar pose: position of the robot's reference point (its mass centre) and heading.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;  // rad, counter-clockwise from world +x

  constexpr Vec2 position() const { return {x, y}; }
  friend constexpr bool operator==(const Pose2&, const Pose2&) = default;
};

// The angle wrapped to (-pi, pi].
inline double wrap_angle(double angle) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double wrapped = std::remainder(angle, two_pi);  // [-pi, pi]
  if (wrapped <= -std::numbers::pi) wrapped += two_pi;
  return wrapped;
}

// Body frame point -> world frame.
inline Vec2 to_world(const Pose2& pose, Vec2 body_point) {
  return pose.position() + rotate(body_point, pose.heading);
}

// The robot's footprint: a rectangle in the body frame (x forward, y left) around the reference
// point. A run takes it from the vehicle parameters (vehicle::Params::footprint, see
// sim/run.hpp footprint_of); the defaults are the same as vehicle::table_a1()'s, RobuLab-10's
// outline as estimated from Table A1 (casters at l_f = 0.215 m and l_r = 0.235 m, track 0.36 m
// plus the wheels): 0.54 m x 0.42 m.
struct Footprint {
  double front = 0.26;       // m, reference point to the front edge
  double rear = 0.28;        // m, reference point to the rear edge
  double half_width = 0.21;  // m, reference point to each side edge

  double bounding_radius() const { return std::hypot(std::max(front, rear), half_width); }
};

// Distance from the reference point to the footprint's edge along the body-frame direction
// `angle` (the reference point lies inside the rectangle).
inline double footprint_extent(const Footprint& footprint, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  double t = INFINITY;
  if (c > 1e-12) t = std::min(t, footprint.front / c);
  if (c < -1e-12) t = std::min(t, footprint.rear / -c);
  if (std::abs(s) > 1e-12) t = std::min(t, footprint.half_width / std::abs(s));
  return t;
}

}  // namespace fuzzynav::sim
