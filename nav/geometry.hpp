// SPDX-License-Identifier: GPL-3.0-or-later
// The navigator's own small geometry: points, poses, the robot's footprint. The navigation layers
// depend on fuzzy_engine and common only (docs/architecture.md), so they do not use sim's types;
// sim converts at the boundary (sim/run.cpp). Conventions as everywhere in fuzzynav: world x
// east, y north, angles counter-clockwise from +x; on the robot x forward, y left (REP-103).
#pragma once

#include <cmath>
#include <numbers>

namespace fuzzynav::nav {

struct Point {
  double x = 0.0;
  double y = 0.0;

  friend constexpr Point operator+(Point a, Point b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Point operator-(Point a, Point b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Point operator*(double s, Point a) { return {s * a.x, s * a.y}; }
  friend constexpr bool operator==(Point a, Point b) = default;
};

inline double distance(Point a, Point b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The position of the robot's reference point and its heading (rad, counter-clockwise from +x).
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;

  constexpr Point position() const { return {x, y}; }
};

// The angle wrapped to (-pi, pi] (the same arithmetic as sim::wrap_angle, so that a bearing the
// navigator computes is bit-for-bit the one the paper's adapter computed).
inline double wrap_angle(double angle) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double wrapped = std::remainder(angle, two_pi);  // [-pi, pi]
  if (wrapped <= -std::numbers::pi) wrapped += two_pi;
  return wrapped;
}

// The bearing of `point` seen from `pose`, relative to the heading, in (-pi, pi] (> 0: to the
// left); 0 when the robot stands on the point.
inline double bearing_to(const Pose& pose, Point point) {
  const double dx = point.x - pose.x, dy = point.y - pose.y;
  if (dx == 0.0 && dy == 0.0) return 0.0;
  return wrap_angle(std::atan2(dy, dx) - pose.heading);
}

// The robot's outline: a rectangle around the reference point in the body frame.
struct Footprint {
  double front = 0.26;       // m, reference point to the front edge
  double rear = 0.28;        // m, reference point to the rear edge
  double half_width = 0.21;  // m, reference point to each side edge

  double bounding_radius() const { return std::hypot(front > rear ? front : rear, half_width); }
};

}  // namespace fuzzynav::nav
