// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/world.hpp"

#include <algorithm>
#include <array>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <cstdio>

namespace fuzzynav::sim {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

struct World::Index {
  using Point = bg::model::point<double, 2, bg::cs::cartesian>;
  using Box = bg::model::box<Point>;
  using Value = std::pair<Box, std::uint32_t>;
  bgi::rtree<Value, bgi::rstar<16>> tree;
};

namespace {

// Two outline segments meeting at less than this angle count as one straight line.
const double kSmoothJointCosine = std::cos(15.0 * std::numbers::pi / 180.0);

// The footprint placed in the world: an oriented rectangle with centre `centre`, unit axes `u`
// (the heading) and `v` (to the left), half-extents hx along u and hy along v.
struct Rectangle {
  Vec2 centre;
  Vec2 u;
  Vec2 v;
  double hx = 0.0;
  double hy = 0.0;

  Rectangle(const Pose2& pose, const Footprint& footprint) {
    u = unit_vector(pose.heading);
    v = perpendicular(u);
    hx = 0.5 * (footprint.front + footprint.rear);
    hy = footprint.half_width;
    centre = pose.position() + 0.5 * (footprint.front - footprint.rear) * u;
  }
  Vec2 corner(double i, double j) const { return centre + (i * hx) * u + (j * hy) * v; }
  // Outward normal and half-extent of face k: 0 front (+u), 1 left (+v), 2 rear (-u), 3 right (-v).
  Vec2 face_normal(int k) const { return k == 0 ? u : k == 1 ? v : k == 2 ? -u : -v; }
  double face_half_extent(int k) const { return k % 2 == 0 ? hx : hy; }
  double face_offset(int k) const { return dot(centre, face_normal(k)) + face_half_extent(k); }
  void face_corners(int k, Vec2& first, Vec2& second) const {
    switch (k) {
      case 0:
        first = corner(1, -1), second = corner(1, 1);
        break;
      case 1:
        first = corner(1, 1), second = corner(-1, 1);
        break;
      case 2:
        first = corner(-1, 1), second = corner(-1, -1);
        break;
      default:
        first = corner(-1, -1), second = corner(1, -1);
        break;
    }
  }
  double projection_radius(Vec2 axis) const {
    return hx * std::abs(dot(u, axis)) + hy * std::abs(dot(v, axis));
  }
  double distance_to(Vec2 point) const {
    const Vec2 d = point - centre;
    const double dx = std::max(std::abs(dot(d, u)) - hx, 0.0);
    const double dy = std::max(std::abs(dot(d, v)) - hy, 0.0);
    return std::hypot(dx, dy);
  }
};

double distance_to_segment(Vec2 point, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double ee = dot(e, e);
  const double s = ee > 0.0 ? std::clamp(dot(point - a, e) / ee, 0.0, 1.0) : 0.0;
  return length(point - (a + s * e));
}

// Clips the segment [p, q] to the slab lo <= dot(x, axis) <= hi; false when nothing is left.
bool clip_to_slab(Vec2& p, Vec2& q, Vec2 axis, double lo, double hi) {
  const double fp = dot(p, axis), fq = dot(q, axis);
  if ((fp < lo && fq < lo) || (fp > hi && fq > hi)) return false;
  const Vec2 p0 = p, q0 = q;
  const double span = fq - fp;
  if (span != 0.0) {
    const double sp = std::clamp((std::clamp(fp, lo, hi) - fp) / span, 0.0, 1.0);
    const double sq = std::clamp((std::clamp(fq, lo, hi) - fp) / span, 0.0, 1.0);
    p = p0 + sp * (q0 - p0);
    q = p0 + sq * (q0 - p0);
  }
  return true;
}

// Separating-axis overlap of the rectangle with a segment (a thin convex body). Returns false
// when they are apart; otherwise appends the contact points of the least-penetration axis.
// The rectangle's own axes are not used when the segment end that would push along them is a
// smooth joint (the next segment of the outline takes over there).
// At most two contacts per call: a small fixed buffer for callers that only ask "do they
// overlap?" (clearance), so that the closed loop's queries allocate nothing.
struct ContactPair {
  std::array<Contact, 2> items;
  std::size_t count = 0;
  void push_back(const Contact& c) {
    if (count < items.size()) items[count++] = c;
  }
  std::size_t size() const { return count; }
};

template <class Out>
bool collide(const Rectangle& r, const Segment& segment, Out& out) {
  const Vec2 edge = segment.b - segment.a;
  const double edge_length = length(edge);
  if (!(edge_length > 0.0)) return false;
  const Vec2 t = (1.0 / edge_length) * edge;
  const Vec2 n = perpendicular(t);

  // The segment's normal axis.
  const double s0 = dot(segment.a, n);
  const double cn = dot(r.centre, n), rn = r.projection_radius(n);
  if (s0 <= cn - rn || s0 >= cn + rn) return false;
  const double push_plus = s0 - (cn - rn), push_minus = (cn + rn) - s0;
  double best_depth = std::min(push_plus, push_minus);
  Vec2 normal = push_plus <= push_minus ? n : -n;
  int face = -1;  // -1: the segment is the reference; k: the rectangle's face k is

  // The rectangle's axes.
  const double normal_depth = best_depth;
  for (int axis = 0; axis < 2; ++axis) {
    const Vec2 w = axis == 0 ? r.u : r.v;
    const double h = axis == 0 ? r.hx : r.hy;
    const double pa = dot(segment.a, w), pb = dot(segment.b, w);
    const double cw = dot(r.centre, w);
    const double smin = std::min(pa, pb), smax = std::max(pa, pb);
    if (smax <= cw - h || smin >= cw + h) return false;
    const double parallel_tolerance = 1e-9 * edge_length;
    // Push the robot along +w (the segment pokes into the face with outward normal -w).
    {
      const double depth = smax - (cw - h);
      const bool end_is_a = pa > pb + parallel_tolerance, end_is_b = pb > pa + parallel_tolerance;
      const bool smooth = (end_is_a && segment.smooth_a) || (end_is_b && segment.smooth_b);
      // Prefer the segment's own normal unless a face is clearly shallower: stable contacts
      // when both are about equal.
      if (!smooth && depth < 0.95 * normal_depth - 1e-4 && depth < best_depth) {
        best_depth = depth;
        normal = w;
        face = axis == 0 ? 2 : 3;
      }
    }
    {
      const double depth = (cw + h) - smin;
      const bool end_is_a = pa < pb - parallel_tolerance, end_is_b = pb < pa - parallel_tolerance;
      const bool smooth = (end_is_a && segment.smooth_a) || (end_is_b && segment.smooth_b);
      if (!smooth && depth < 0.95 * normal_depth - 1e-4 && depth < best_depth) {
        best_depth = depth;
        normal = -w;
        face = axis == 0 ? 0 : 1;
      }
    }
  }

  const std::size_t before = out.size();
  if (face < 0) {
    // Reference: the segment; incident: the rectangle's face most against the normal.
    int incident = 0;
    double lowest = 2.0;
    for (int k = 0; k < 4; ++k) {
      const double alignment = dot(r.face_normal(k), normal);
      if (alignment < lowest) lowest = alignment, incident = k;
    }
    Vec2 p, q;
    r.face_corners(incident, p, q);
    if (clip_to_slab(p, q, t, dot(segment.a, t), dot(segment.b, t))) {
      for (Vec2 point : {p, q}) {
        const double depth = -dot(point - segment.a, normal);
        if (depth > 0.0) out.push_back({point, normal, depth, segment.body});
      }
    }
    if (out.size() == before) {  // no clipped point: the deepest corner
      Vec2 deepest = r.corner(1, 1);
      for (double i : {-1.0, 1.0})
        for (double j : {-1.0, 1.0})
          if (dot(r.corner(i, j), normal) < dot(deepest, normal)) deepest = r.corner(i, j);
      out.push_back({deepest, normal, best_depth, segment.body});
    }
  } else {
    // Reference: the rectangle's face `face` (outward normal = -normal); incident: the segment.
    const Vec2 m = r.face_normal(face);
    const Vec2 tangent = perpendicular(m);
    const double tc = dot(r.centre, tangent), th = r.face_half_extent((face + 1) % 4);
    Vec2 p = segment.a, q = segment.b;
    if (clip_to_slab(p, q, tangent, tc - th, tc + th)) {
      const double offset = r.face_offset(face);
      for (Vec2 point : {p, q}) {
        const double depth = offset - dot(point, m);
        if (depth > 0.0) out.push_back({point, normal, depth, segment.body});
      }
    }
    if (out.size() == before) {
      const Vec2 end = dot(segment.a, normal) > dot(segment.b, normal) ? segment.a : segment.b;
      out.push_back({end, normal, best_depth, segment.body});
    }
  }
  return true;
}

template <class Out>
bool collide(const Rectangle& r, const Circle& circle, Out& out) {
  const Vec2 d = circle.center - r.centre;
  const double x = dot(d, r.u), y = dot(d, r.v);
  const double qx = std::clamp(x, -r.hx, r.hx), qy = std::clamp(y, -r.hy, r.hy);
  const bool inside = qx == x && qy == y;
  if (!inside) {
    const Vec2 closest = r.centre + qx * r.u + qy * r.v;
    const Vec2 away = closest - circle.center;
    const double distance = length(away);
    if (distance >= circle.radius) return false;
    out.push_back({closest, (1.0 / distance) * away, circle.radius - distance, circle.body});
    return true;
  }
  // The centre is inside the footprint: push out through the nearest face.
  const double gaps[4] = {r.hx - x, r.hy - y, r.hx + x, r.hy + y};
  int face = 0;
  for (int k = 1; k < 4; ++k)
    if (gaps[k] < gaps[face]) face = k;
  const Vec2 m = r.face_normal(face);
  out.push_back({circle.center - circle.radius * m, -m, gaps[face] + circle.radius, circle.body});
  return true;
}

double distance_between(const Rectangle& r, const Segment& segment) {
  ContactPair scratch;
  if (collide(r, segment, scratch)) return 0.0;
  double best = std::min(r.distance_to(segment.a), r.distance_to(segment.b));
  for (double i : {-1.0, 1.0})
    for (double j : {-1.0, 1.0})
      best = std::min(best, distance_to_segment(r.corner(i, j), segment.a, segment.b));
  return best;
}

std::optional<RayHit> ray_segment(Vec2 origin, Vec2 direction, double max_distance, const Segment& s) {
  const Vec2 e = s.b - s.a;
  const double denominator = cross(direction, e);
  if (std::abs(denominator) < 1e-15) return std::nullopt;  // parallel: a grazing ray sees nothing
  const Vec2 w = s.a - origin;
  const double t = cross(w, e) / denominator;
  const double along = cross(w, direction) / denominator;
  if (t < 0.0 || t > max_distance || along < 0.0 || along > 1.0) return std::nullopt;
  Vec2 normal = (1.0 / length(e)) * perpendicular(e);
  if (dot(normal, direction) > 0.0) normal = -normal;
  return RayHit{t, origin + t * direction, normal, s.body};
}

std::optional<RayHit> ray_circle(Vec2 origin, Vec2 direction, double max_distance, const Circle& c) {
  const Vec2 f = origin - c.center;
  const double b = dot(f, direction);
  const double k = dot(f, f) - c.radius * c.radius;
  const double discriminant = b * b - k;
  if (discriminant < 0.0) return std::nullopt;
  const double root = std::sqrt(discriminant);
  double t = -b - root;
  if (t < 0.0) t = -b + root;  // the origin is inside: the circle's outline is hit from within
  if (t < 0.0 || t > max_distance) return std::nullopt;
  const Vec2 point = origin + t * direction;
  Vec2 normal = (1.0 / c.radius) * (point - c.center);
  if (dot(normal, direction) > 0.0) normal = -normal;
  return RayHit{t, point, normal, c.body};
}

Bounds box_of(const std::vector<Vec2>& points) {
  Bounds box{points.front(), points.front()};
  for (Vec2 p : points) {
    box.min = {std::min(box.min.x, p.x), std::min(box.min.y, p.y)};
    box.max = {std::max(box.max.x, p.x), std::max(box.max.y, p.y)};
  }
  return box;
}

}  // namespace

BodySlope slope_in_body_frame(const Ground& ground, double heading) {
  const double steepest = std::sin(ground.slope);
  const double relative = heading - ground.slope_direction;
  return {std::asin(steepest * std::cos(relative)), std::asin(-steepest * std::sin(relative))};
}

bool point_in_polygon(Vec2 point, std::span<const Vec2> polygon) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec2 a = polygon[i], b = polygon[j];
    if ((a.y > point.y) != (b.y > point.y) && point.x < (b.x - a.x) * (point.y - a.y) / (b.y - a.y) + a.x)
      inside = !inside;
  }
  return inside;
}

World::World(const Scenario& scenario)
    : World(scenario.walls, scenario.obstacles, scenario.ground, scenario.zones) {}

World::World(const std::vector<Wall>& walls, const std::vector<Obstacle>& obstacles, const Ground& ground,
             const std::vector<GroundZone>& zones)
    : ground_(ground), index_(std::make_unique<Index>()) {
  for (const GroundZone& zone : zones)
    if (zone.polygon.size() >= 3) zones_.push_back({zone.polygon, box_of(zone.polygon), zone.ground(ground)});
  build(walls, obstacles);
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::build(const std::vector<Wall>& walls, const std::vector<Obstacle>& obstacles) {
  auto add_outline = [this](const std::vector<Vec2>& points, bool closed, std::uint32_t body) {
    // Drop repeated points, so every segment has a direction.
    std::vector<Vec2> p;
    for (Vec2 point : points)
      if (p.empty() || length(point - p.back()) > 1e-12) p.push_back(point);
    if (closed && p.size() > 1 && length(p.front() - p.back()) <= 1e-12) p.pop_back();
    if (p.size() < 2) return;
    const std::size_t count = closed ? p.size() : p.size() - 1;
    const std::size_t first = segments_.size();
    for (std::size_t i = 0; i < count; ++i)
      segments_.push_back({p[i], p[(i + 1) % p.size()], body, false, false});
    auto direction = [](const Segment& s) { return (1.0 / length(s.b - s.a)) * (s.b - s.a); };
    for (std::size_t i = 0; i + 1 < count || (closed && i < count); ++i) {
      Segment& current = segments_[first + i];
      Segment& next = segments_[first + (i + 1) % count];
      if (&current == &next) break;
      if (dot(direction(current), direction(next)) > kSmoothJointCosine)
        current.smooth_b = next.smooth_a = true;
    }
  };
  std::uint32_t body = 0;
  for (const Wall& wall : walls) add_outline(wall.points, wall.closed && wall.points.size() > 2, body++);
  for (const Obstacle& obstacle : obstacles) {
    if (const auto* rectangle = std::get_if<RectangleObstacle>(&obstacle)) {
      const double hx = 0.5 * rectangle->size.x, hy = 0.5 * rectangle->size.y;
      std::vector<Vec2> corners;
      for (Vec2 c : {Vec2{hx, -hy}, Vec2{hx, hy}, Vec2{-hx, hy}, Vec2{-hx, -hy}})
        corners.push_back(rectangle->center + rotate(c, rectangle->angle));
      add_outline(corners, true, body);
    } else if (const auto* circle = std::get_if<CircleObstacle>(&obstacle)) {
      circles_.push_back({circle->center, circle->radius, body});
    } else if (const auto* polygon = std::get_if<PolygonObstacle>(&obstacle)) {
      add_outline(polygon->points, true, body);
    }
    ++body;
  }
  body_count_ = body;

  std::vector<Index::Value> values;
  values.reserve(segments_.size() + circles_.size());
  bool first = true;
  auto extend = [&](Vec2 lo, Vec2 hi) {
    if (first) bounds_ = {lo, hi}, first = false;
    bounds_.min = {std::min(bounds_.min.x, lo.x), std::min(bounds_.min.y, lo.y)};
    bounds_.max = {std::max(bounds_.max.x, hi.x), std::max(bounds_.max.y, hi.y)};
  };
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    const Vec2 lo{std::min(s.a.x, s.b.x), std::min(s.a.y, s.b.y)},
        hi{std::max(s.a.x, s.b.x), std::max(s.a.y, s.b.y)};
    values.push_back({Index::Box({lo.x, lo.y}, {hi.x, hi.y}), static_cast<std::uint32_t>(i)});
    extend(lo, hi);
  }
  for (std::size_t i = 0; i < circles_.size(); ++i) {
    const Circle& c = circles_[i];
    const Vec2 lo = c.center - Vec2{c.radius, c.radius}, hi = c.center + Vec2{c.radius, c.radius};
    values.push_back(
        {Index::Box({lo.x, lo.y}, {hi.x, hi.y}), static_cast<std::uint32_t>(segments_.size() + i)});
    extend(lo, hi);
  }
  index_->tree = bgi::rtree<Index::Value, bgi::rstar<16>>(values.begin(), values.end());  // packed build
}

void World::query_box(Vec2 min, Vec2 max, std::vector<std::uint32_t>& out) const {
  const std::size_t before = out.size();
  const Index::Box box({min.x, min.y}, {max.x, max.y});
  index_->tree.query(bgi::intersects(box),
                     boost::make_function_output_iterator(
                         [&out](const Index::Value& value) { out.push_back(value.second); }));
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(before), out.end());  // deterministic order
}

std::optional<RayHit> World::cast_ray(Vec2 origin, Vec2 direction, double max_distance) const {
  std::vector<std::uint32_t> candidates;
  const Vec2 end = origin + max_distance * direction;
  query_box({std::min(origin.x, end.x), std::min(origin.y, end.y)},
            {std::max(origin.x, end.x), std::max(origin.y, end.y)}, candidates);
  return cast_ray(origin, direction, max_distance, candidates);
}

std::optional<RayHit> World::cast_ray(Vec2 origin, Vec2 direction, double max_distance,
                                      std::span<const std::uint32_t> candidates) const {
  std::optional<RayHit> best;
  double reach = max_distance;
  const std::size_t segment_count = segments_.size();
  for (std::uint32_t index : candidates) {
    const std::optional<RayHit> hit =
        index < segment_count ? ray_segment(origin, direction, reach, segments_[index])
                              : ray_circle(origin, direction, reach, circles_[index - segment_count]);
    if (hit && (!best || hit->distance < best->distance)) {
      best = hit;
      reach = hit->distance;
    }
  }
  return best;
}

void World::contacts(const Pose2& pose, const Footprint& footprint, std::vector<Contact>& out) const {
  std::vector<std::uint32_t> candidates;
  const double reach = footprint.bounding_radius();
  query_box(pose.position() - Vec2{reach, reach}, pose.position() + Vec2{reach, reach}, candidates);
  contacts(pose, footprint, candidates, out);
}

void World::contacts(const Pose2& pose, const Footprint& footprint, std::span<const std::uint32_t> candidates,
                     std::vector<Contact>& out) const {
  out.clear();
  if (candidates.empty()) return;
  const Rectangle r(pose, footprint);
  const double reach = footprint.bounding_radius();
  const std::size_t segment_count = segments_.size();
  for (std::uint32_t index : candidates) {
    if (index < segment_count) {
      const Segment& s = segments_[index];
      // Cheap rejection: the segment's distance from the reference point exceeds the footprint.
      if (distance_to_segment(pose.position(), s.a, s.b) >= reach) continue;
      collide(r, s, out);
    } else {
      const Circle& c = circles_[index - segment_count];
      if (length(c.center - pose.position()) >= reach + c.radius) continue;
      collide(r, c, out);
    }
  }
  // One obstacle corner inside the robot shows up once per edge that meets there: keep one.
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = out.size(); j-- > i + 1;)
      if (length(out[i].point - out[j].point) < 1e-9 && dot(out[i].normal, out[j].normal) > 1.0 - 1e-9) {
        out[i].depth = std::max(out[i].depth, out[j].depth);
        out.erase(out.begin() + static_cast<std::ptrdiff_t>(j));
      }
}

double World::clearance(const Pose2& pose, const Footprint& footprint, double max_distance) const {
  std::vector<std::uint32_t> candidates;
  const double reach = footprint.bounding_radius() + max_distance;
  query_box(pose.position() - Vec2{reach, reach}, pose.position() + Vec2{reach, reach}, candidates);
  return clearance(pose, footprint, max_distance, candidates);
}

double World::clearance(const Pose2& pose, const Footprint& footprint, double max_distance,
                        std::span<const std::uint32_t> candidates) const {
  const Rectangle r(pose, footprint);
  const double reach = footprint.bounding_radius();
  double best = max_distance;
  const std::size_t segment_count = segments_.size();
  for (std::uint32_t index : candidates) {
    if (index < segment_count) {
      const Segment& s = segments_[index];
      if (distance_to_segment(pose.position(), s.a, s.b) - reach >= best) continue;
      best = std::min(best, distance_between(r, s));
    } else {
      const Circle& c = circles_[index - segment_count];
      best = std::min(best, std::max(0.0, r.distance_to(c.center) - c.radius));
    }
    if (best <= 0.0) return 0.0;
  }
  return best;
}

int World::zone_at(Vec2 point) const {
  for (std::size_t i = zones_.size(); i-- > 0;) {
    const Zone& zone = zones_[i];
    if (point.x < zone.box.min.x || point.x > zone.box.max.x || point.y < zone.box.min.y ||
        point.y > zone.box.max.y)
      continue;
    if (point_in_polygon(point, zone.polygon)) return static_cast<int>(i);
  }
  return -1;
}

Ground World::ground_at(Vec2 point) const {
  const int zone = zone_at(point);
  return zone < 0 ? ground_ : zones_[static_cast<std::size_t>(zone)].ground;
}

LocalQuery::LocalQuery(const World& world, double radius, double margin)
    : world_(&world), radius_(radius), margin_(margin) {
  // Room for every primitive: a refresh inside the closed loop never allocates.
  candidates_.reserve(world.segments().size() + world.circles().size());
}

std::span<const std::uint32_t> LocalQuery::near(Vec2 position) {
  if (!valid_ || length(position - centre_) > margin_) {
    candidates_.clear();
    const double half = radius_ + margin_;
    world_->query_box(position - Vec2{half, half}, position + Vec2{half, half}, candidates_);
    centre_ = position;
    valid_ = true;
    ++refreshes_;
  }
  return candidates_;
}

bool point_in_obstacle(Vec2 point, const Obstacle& obstacle) {
  if (const auto* r = std::get_if<RectangleObstacle>(&obstacle)) {
    const Vec2 local = rotate(point - r->center, -r->angle);
    return std::abs(local.x) <= 0.5 * r->size.x && std::abs(local.y) <= 0.5 * r->size.y;
  }
  if (const auto* c = std::get_if<CircleObstacle>(&obstacle)) return length(point - c->center) <= c->radius;
  if (const auto* p = std::get_if<PolygonObstacle>(&obstacle)) return point_in_polygon(point, p->points);
  return false;
}

std::vector<PlacementError> placement_errors(const Scenario& scenario, const World& world,
                                             const Footprint& footprint) {
  std::vector<PlacementError> errors;
  const auto body_name = [&](std::uint32_t body) {
    const std::size_t walls = scenario.walls.size();
    return body < walls ? "wall " + std::to_string(body) : "obstacle " + std::to_string(body - walls);
  };
  const Pose2 start = scenario.start.pose();
  // Overlapping outlines (a contact), or the whole footprint inside a solid (no outline met:
  // its reference point is inside).
  std::vector<Contact> contacts;
  world.contacts(start, footprint, contacts);
  std::string met;
  if (!contacts.empty()) {
    met = body_name(contacts.front().body);
  } else {
    for (std::size_t i = 0; i < scenario.obstacles.size() && met.empty(); ++i)
      if (point_in_obstacle(start.position(), scenario.obstacles[i])) met = "obstacle " + std::to_string(i);
  }
  if (!met.empty()) {
    char size[64];
    std::snprintf(size, sizeof size, "%g m x %g m", footprint.front + footprint.rear,
                  2.0 * footprint.half_width);
    errors.push_back({"/start", "the robot's footprint at the start (" + std::string(size) + ") overlaps " +
                                    met + ": the robot must start clear of every wall and obstacle"});
  }
  for (std::size_t i = 0; i < scenario.obstacles.size(); ++i)
    if (point_in_obstacle(scenario.target, scenario.obstacles[i])) {
      errors.push_back(
          {"/target", "the target lies inside obstacle " + std::to_string(i) + ": it cannot be reached"});
      break;
    }
  return errors;
}

}  // namespace fuzzynav::sim
