// SPDX-License-Identifier: GPL-3.0-or-later
// The world of a run: the walls and obstacles as segments and circles under an R-tree, and the
// ground zones. Answers the three questions the closed loop asks: what does a ray hit (range
// sensors), where does the robot's footprint touch the world (the vehicle's impact model), and
// what ground is under a point (friction, rolling resistance, slope).
//
// A World is immutable once built and may be shared by runs on several threads; the per-run
// caches (LocalQuery) are separate objects. Boost.Geometry stays inside world.cpp.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "sim/geometry.hpp"
#include "sim/scenario.hpp"

namespace fuzzynav::sim {

// A straight piece of a wall or of an obstacle's outline. An end is `smooth` where the outline
// continues almost straight (within 15 degrees) into the next segment: such an end is no corner
// and never pushes the robot sideways (no "ghost" contacts where a long wall is split).
struct Segment {
  Vec2 a;
  Vec2 b;
  std::uint32_t body = 0;  // which wall or obstacle: walls first, then obstacles, in file order
  bool smooth_a = false;
  bool smooth_b = false;
};

struct Circle {
  Vec2 center;
  double radius = 0.0;
  std::uint32_t body = 0;
};

struct RayHit {
  double distance = 0.0;  // from the ray's origin, m
  Vec2 point;
  Vec2 normal;  // unit, facing the ray
  std::uint32_t body = 0;
};

// One point where the footprint overlaps the world. `normal` is the unit normal out of the
// obstacle (towards the robot): moving the robot by `depth * normal` separates it there.
// `point` is the deepest point of the overlap: a robot corner inside the obstacle, or an
// obstacle corner inside the robot.
struct Contact {
  Vec2 point;
  Vec2 normal;
  double depth = 0.0;  // m, > 0
  std::uint32_t body = 0;
};

// The ground's inclination as the robot feels it (paper Fig. 2): `pitch` (gamma_x) > 0 when the
// ground rises ahead of the robot, `roll` (gamma_y) > 0 when it rises to the robot's left.
// The same convention and formula as the vehicle model (docs/model.md, "Vertical loads,
// slopes"): world coordinates lie in the floor plane, so sin(gamma_x) = sin(slope)
// cos(heading - slope_direction) and sin(gamma_y) = -sin(slope) sin(heading - slope_direction).
struct BodySlope {
  double pitch = 0.0;  // rad
  double roll = 0.0;   // rad
};
BodySlope slope_in_body_frame(const Ground& ground, double heading);

class World {
 public:
  explicit World(const Scenario& scenario);
  World(const std::vector<Wall>& walls, const std::vector<Obstacle>& obstacles, const Ground& ground = {},
        const std::vector<GroundZone>& zones = {});
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  std::span<const Segment> segments() const { return segments_; }
  std::span<const Circle> circles() const { return circles_; }
  std::size_t body_count() const { return body_count_; }
  Bounds bounds() const { return bounds_; }  // of all walls and obstacles (zero box if empty)

  // Primitives are numbered segments first, then circles. Appends to `out`, in increasing
  // order, every primitive whose bounding box meets the box [min, max].
  void query_box(Vec2 min, Vec2 max, std::vector<std::uint32_t>& out) const;

  // The nearest hit of the ray origin + t * direction (unit), 0 <= t <= max_distance.
  std::optional<RayHit> cast_ray(Vec2 origin, Vec2 direction, double max_distance) const;
  // The same against the given primitives only (from query_box or a LocalQuery).
  std::optional<RayHit> cast_ray(Vec2 origin, Vec2 direction, double max_distance,
                                 std::span<const std::uint32_t> candidates) const;

  // The footprint at `pose` against the world: appends the contacts to `out` (cleared first).
  void contacts(const Pose2& pose, const Footprint& footprint, std::vector<Contact>& out) const;
  void contacts(const Pose2& pose, const Footprint& footprint, std::span<const std::uint32_t> candidates,
                std::vector<Contact>& out) const;

  // The distance between the footprint at `pose` and the nearest wall or obstacle, 0 when they
  // overlap, `max_distance` when nothing is nearer than that.
  double clearance(const Pose2& pose, const Footprint& footprint, double max_distance) const;
  double clearance(const Pose2& pose, const Footprint& footprint, double max_distance,
                   std::span<const std::uint32_t> candidates) const;

  // The ground under `point`: the last zone that contains it, else the scenario's ground.
  Ground ground_at(Vec2 point) const;
  // Index of that zone, or -1 outside every zone.
  int zone_at(Vec2 point) const;
  // The zones (those with a polygon of at least three points, in file order) and the ground
  // outside them: zone_at's indices refer to zone_ground(index).
  std::size_t zone_count() const { return zones_.size(); }
  const Ground& zone_ground(std::size_t index) const { return zones_[index].ground; }
  const Ground& base_ground() const { return ground_; }

 private:
  struct Index;
  struct Zone {
    std::vector<Vec2> polygon;
    Bounds box;
    Ground ground;
  };
  void build(const std::vector<Wall>& walls, const std::vector<Obstacle>& obstacles);

  std::vector<Segment> segments_;
  std::vector<Circle> circles_;
  std::size_t body_count_ = 0;
  Bounds bounds_;
  Ground ground_;
  std::vector<Zone> zones_;
  std::unique_ptr<Index> index_;
};

// A per-run cache of the primitives near the robot: one R-tree query serves every step until
// the robot has moved more than `margin`. Shapes queried through it must lie within `radius`
// of the position passed to near().
class LocalQuery {
 public:
  LocalQuery(const World& world, double radius, double margin);
  std::span<const std::uint32_t> near(Vec2 position);
  long refreshes() const { return refreshes_; }  // R-tree queries made so far

 private:
  const World* world_;
  double radius_;
  double margin_;
  Vec2 centre_;
  bool valid_ = false;
  long refreshes_ = 0;
  std::vector<std::uint32_t> candidates_;
};

// Whether `point` lies inside the polygon (even-odd rule; points on an edge may go either way).
bool point_in_polygon(Vec2 point, std::span<const Vec2> polygon);

// Whether `point` lies inside the solid obstacle (a rectangle, circle or polygon).
bool point_in_obstacle(Vec2 point, const Obstacle& obstacle);

// What is wrong with where a scenario puts the robot: the footprint at the start pose touches or
// overlaps a wall or an obstacle (a robot inside a solid would be pushed out by the impact
// model, teleported), or the target lies inside an obstacle. Each names the scenario member
// ("/start", "/target") and says what it meets. `world` must have been built from `scenario`.
struct PlacementError {
  std::string pointer;
  std::string message;
};
std::vector<PlacementError> placement_errors(const Scenario& scenario, const World& world,
                                             const Footprint& footprint);

}  // namespace fuzzynav::sim
