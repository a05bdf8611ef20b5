// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/grid_path.hpp"

#include <algorithm>
#include <charconv>
#include <string>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <variant>

#include "sim/world.hpp"

namespace fuzzynav::sim {
namespace {

std::string shortest_text(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

// std::sqrt is correctly rounded everywhere (IEEE 754), std::hypot is not required to be: the
// grid uses the former so that its values are the same on every platform.
double norm(Vec2 v) { return std::sqrt(v.x * v.x + v.y * v.y); }

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double length_squared = dot(ab, ab);
  double t = length_squared > 0.0 ? dot(p - a, ab) / length_squared : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return norm(p - (a + t * ab));
}

std::vector<Vec2> rectangle_corners(const RectangleObstacle& r) {
  const double hx = 0.5 * r.size.x, hy = 0.5 * r.size.y;
  std::vector<Vec2> corners;
  for (const Vec2 local : {Vec2{hx, hy}, Vec2{-hx, hy}, Vec2{-hx, -hy}, Vec2{hx, -hy}})
    corners.push_back(r.center + rotate(local, r.angle));
  return corners;
}

void include(Bounds& box, Vec2 p) {
  box.min.x = std::min(box.min.x, p.x);
  box.min.y = std::min(box.min.y, p.y);
  box.max.x = std::max(box.max.x, p.x);
  box.max.y = std::max(box.max.y, p.y);
}

Bounds scenario_box(const Scenario& s) {
  constexpr double big = std::numeric_limits<double>::max();
  Bounds box{{big, big}, {-big, -big}};
  for (const Wall& w : s.walls)
    for (Vec2 p : w.points) include(box, p);
  for (const Obstacle& o : s.obstacles) {
    if (const auto* c = std::get_if<CircleObstacle>(&o)) {
      include(box, c->center - Vec2{c->radius, c->radius});
      include(box, c->center + Vec2{c->radius, c->radius});
    } else if (const auto* r = std::get_if<RectangleObstacle>(&o)) {
      for (Vec2 p : rectangle_corners(*r)) include(box, p);
    } else if (const auto* p = std::get_if<PolygonObstacle>(&o)) {
      for (Vec2 q : p->points) include(box, q);
    }
  }
  include(box, s.start.pose().position());
  include(box, s.target);
  return box;
}

}  // namespace

ClearanceGrid::ClearanceGrid(const Scenario& scenario, double resolution, double max_distance, double margin)
    : resolution_(resolution), max_distance_(max_distance) {
  Bounds box = scenario_box(scenario);
  box.min = box.min - Vec2{margin, margin};
  box.max = box.max + Vec2{margin, margin};
  *this = ClearanceGrid(scenario.walls, scenario.obstacles, box, resolution, max_distance);
}

ClearanceGrid::ClearanceGrid(const std::vector<Wall>& walls, const std::vector<Obstacle>& obstacles,
                             Bounds region, double resolution, double max_distance)
    : origin_(region.min), resolution_(resolution), max_distance_(max_distance) {
  if (!(resolution > 0.0) || !(max_distance >= 0.0) || !(region.max.x > region.min.x) ||
      !(region.max.y > region.min.y))
    throw std::invalid_argument("ClearanceGrid: a positive resolution and a non-empty region are needed");
  const double cells_x = std::ceil((region.max.x - region.min.x) / resolution);
  const double cells_y = std::ceil((region.max.y - region.min.y) / resolution);
  // A generated world is tens of metres across (the paper labyrinth: 150 000 cells at 5 cm);
  // this bound (100 m x 100 m at 5 cm, 16 MB) keeps a hostile or mistaken world (10^6 m
  // coordinates) from allocating gigabytes: it is refused, not rasterised.
  constexpr double kMaxCells = 4.0e6;
  if (cells_x * cells_y > kMaxCells)
    throw std::invalid_argument("the world is too large for a grid of " + shortest_text(resolution) +
                                " m cells (at most 4 million): use a coarser resolution");
  width_ = static_cast<int>(cells_x);
  height_ = static_cast<int>(cells_y);
  clearance_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_),
                    static_cast<float>(max_distance_));
  build(walls, obstacles);
}

void ClearanceGrid::build(const std::vector<Wall>& walls, const std::vector<Obstacle>& obstacles) {
  for (const Wall& wall : walls) {
    for (std::size_t p = 0; p + 1 < wall.points.size(); ++p)
      stamp_segment(wall.points[p], wall.points[p + 1]);
    if (wall.closed && wall.points.size() >= 3) stamp_segment(wall.points.back(), wall.points.front());
  }
  for (const Obstacle& obstacle : obstacles) {
    if (const auto* c = std::get_if<CircleObstacle>(&obstacle)) {
      stamp_circle(c->center, c->radius);
    } else if (const auto* r = std::get_if<RectangleObstacle>(&obstacle)) {
      stamp_rectangle(*r);
    } else {
      const std::vector<Vec2> outline = std::holds_alternative<RectangleObstacle>(obstacle)
                                            ? rectangle_corners(std::get<RectangleObstacle>(obstacle))
                                            : std::get<PolygonObstacle>(obstacle).points;
      for (std::size_t p = 0; p < outline.size(); ++p)
        stamp_segment(outline[p], outline[(p + 1) % outline.size()]);
      fill_polygon(outline);
    }
  }
}

std::optional<std::pair<int, int>> ClearanceGrid::cell_of(Vec2 point) const {
  const double fx = std::floor((point.x - origin_.x) / resolution_);
  const double fy = std::floor((point.y - origin_.y) / resolution_);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_)) return std::nullopt;
  return std::pair{static_cast<int>(fx), static_cast<int>(fy)};
}

Vec2 ClearanceGrid::centre_of(int i, int j) const {
  return {origin_.x + (i + 0.5) * resolution_, origin_.y + (j + 0.5) * resolution_};
}

double ClearanceGrid::clearance_at(Vec2 point) const {
  const auto cell = cell_of(point);
  return cell ? at(cell->first, cell->second) : 0.0;
}

void ClearanceGrid::stamp_segment(Vec2 a, Vec2 b) {
  // Only cells within max_distance of the segment can get a smaller value than the cap.
  const double reach = max_distance_ + resolution_;
  const int i0 =
      std::max(0, static_cast<int>(std::floor((std::min(a.x, b.x) - reach - origin_.x) / resolution_)));
  const int j0 =
      std::max(0, static_cast<int>(std::floor((std::min(a.y, b.y) - reach - origin_.y) / resolution_)));
  const int i1 = std::min(
      width_ - 1, static_cast<int>(std::floor((std::max(a.x, b.x) + reach - origin_.x) / resolution_)));
  const int j1 = std::min(
      height_ - 1, static_cast<int>(std::floor((std::max(a.y, b.y) + reach - origin_.y) / resolution_)));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      float& cell = clearance_[index(i, j)];
      const double d = point_segment_distance(centre_of(i, j), a, b);
      if (d < cell) cell = static_cast<float>(d);
    }
}

void ClearanceGrid::stamp_circle(Vec2 centre, double radius) {
  const double reach = radius + max_distance_ + resolution_;
  const int i0 = std::max(0, static_cast<int>(std::floor((centre.x - reach - origin_.x) / resolution_)));
  const int j0 = std::max(0, static_cast<int>(std::floor((centre.y - reach - origin_.y) / resolution_)));
  const int i1 =
      std::min(width_ - 1, static_cast<int>(std::floor((centre.x + reach - origin_.x) / resolution_)));
  const int j1 =
      std::min(height_ - 1, static_cast<int>(std::floor((centre.y + reach - origin_.y) / resolution_)));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      float& cell = clearance_[index(i, j)];
      const double d = std::max(0.0, norm(centre_of(i, j) - centre) - radius);
      if (d < cell) cell = static_cast<float>(d);
    }
}

void ClearanceGrid::stamp_rectangle(const RectangleObstacle& rectangle) {
  // One pass over the box's neighbourhood with the distance to the rectangle in its own frame
  // (0 inside), instead of four segment passes and a polygon fill.
  const double hx = 0.5 * rectangle.size.x, hy = 0.5 * rectangle.size.y;
  const double reach = hx + hy + max_distance_ + resolution_;
  const Vec2 centre = rectangle.center;
  const int i0 = std::max(0, static_cast<int>(std::floor((centre.x - reach - origin_.x) / resolution_)));
  const int j0 = std::max(0, static_cast<int>(std::floor((centre.y - reach - origin_.y) / resolution_)));
  const int i1 =
      std::min(width_ - 1, static_cast<int>(std::floor((centre.x + reach - origin_.x) / resolution_)));
  const int j1 =
      std::min(height_ - 1, static_cast<int>(std::floor((centre.y + reach - origin_.y) / resolution_)));
  const double c = std::cos(rectangle.angle), s = std::sin(rectangle.angle);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const Vec2 offset = centre_of(i, j) - centre;
      const double x = c * offset.x + s * offset.y, y = -s * offset.x + c * offset.y;
      const double dx = std::max(std::abs(x) - hx, 0.0), dy = std::max(std::abs(y) - hy, 0.0);
      const double d = std::sqrt(dx * dx + dy * dy);
      float& cell = clearance_[index(i, j)];
      if (d < cell) cell = static_cast<float>(d);
    }
}

void ClearanceGrid::fill_polygon(const std::vector<Vec2>& polygon) {
  if (polygon.size() < 3) return;
  Bounds box{polygon.front(), polygon.front()};
  for (Vec2 p : polygon) include(box, p);
  const int i0 = std::max(0, static_cast<int>(std::floor((box.min.x - origin_.x) / resolution_)));
  const int j0 = std::max(0, static_cast<int>(std::floor((box.min.y - origin_.y) / resolution_)));
  const int i1 = std::min(width_ - 1, static_cast<int>(std::floor((box.max.x - origin_.x) / resolution_)));
  const int j1 = std::min(height_ - 1, static_cast<int>(std::floor((box.max.y - origin_.y) / resolution_)));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (point_in_polygon(centre_of(i, j), polygon)) clearance_[index(i, j)] = 0.0f;
}

bool grid_reachable(const ClearanceGrid& grid, Vec2 from, Vec2 to, double min_clearance) {
  const auto start = grid.cell_of(from);
  const auto goal = grid.cell_of(to);
  if (!start || !goal) return false;
  auto free = [&](int i, int j) { return grid.inside(i, j) && grid.at(i, j) >= min_clearance; };
  if (!free(start->first, start->second) || !free(goal->first, goal->second)) return false;
  std::vector<std::uint8_t> seen(
      static_cast<std::size_t>(grid.width()) * static_cast<std::size_t>(grid.height()), 0);
  auto id = [&](int i, int j) {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(grid.width()) + i;
  };
  std::vector<std::pair<int, int>> stack{*start};
  seen[id(start->first, start->second)] = 1;
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (i == goal->first && j == goal->second) return true;
    for (const auto& [di, dj] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const int ni = i + di, nj = j + dj;
      if (!free(ni, nj) || seen[id(ni, nj)]) continue;
      seen[id(ni, nj)] = 1;
      stack.push_back({ni, nj});
    }
  }
  return false;
}

namespace {

// Whether the straight segment a-b stays on cells with at least `min_clearance`.
bool line_of_sight(const ClearanceGrid& grid, Vec2 a, Vec2 b, double min_clearance) {
  const double distance = norm(b - a);
  const int samples = std::max(1, static_cast<int>(std::ceil(distance / (0.25 * grid.resolution()))));
  for (int k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) / samples;
    if (grid.clearance_at(a + t * (b - a)) < min_clearance) return false;
  }
  return true;
}

}  // namespace

std::optional<GridPath> grid_shortest_path(const ClearanceGrid& grid, Vec2 from, Vec2 to,
                                           double min_clearance) {
  const auto start = grid.cell_of(from);
  const auto goal = grid.cell_of(to);
  if (!start || !goal) return std::nullopt;
  const int width = grid.width();
  auto free = [&](int i, int j) { return grid.inside(i, j) && grid.at(i, j) >= min_clearance; };
  if (!free(start->first, start->second) || !free(goal->first, goal->second)) return std::nullopt;
  auto id = [&](int i, int j) { return static_cast<std::size_t>(j) * static_cast<std::size_t>(width) + i; };

  const std::size_t cells = static_cast<std::size_t>(width) * static_cast<std::size_t>(grid.height());
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  std::vector<double> cost(cells, kInfinity);
  std::vector<std::int64_t> parent(cells, -1);
  std::vector<std::uint8_t> closed(cells, 0);
  const double straight = grid.resolution(), diagonal = grid.resolution() * std::sqrt(2.0);
  auto heuristic = [&](int i, int j) {  // octile distance: admissible on the 8-connected grid
    const double dx = std::abs(i - goal->first), dy = std::abs(j - goal->second);
    return straight * (std::max(dx, dy) - std::min(dx, dy)) + diagonal * std::min(dx, dy);
  };
  // (estimated total, cell): ties resolved by the cell index, so the search order is fixed.
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const std::size_t start_id = id(start->first, start->second), goal_id = id(goal->first, goal->second);
  cost[start_id] = 0.0;
  open.push({heuristic(start->first, start->second), start_id});
  while (!open.empty()) {
    const std::size_t current = open.top().second;
    open.pop();
    if (closed[current]) continue;
    closed[current] = 1;
    if (current == goal_id) break;
    const int i = static_cast<int>(current % static_cast<std::size_t>(width));
    const int j = static_cast<int>(current / static_cast<std::size_t>(width));
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const int ni = i + di, nj = j + dj;
        if (!free(ni, nj)) continue;
        if (di != 0 && dj != 0 && (!free(i + di, j) || !free(i, j + dj))) continue;  // no corner cutting
        const std::size_t next = id(ni, nj);
        if (closed[next]) continue;
        const double candidate = cost[current] + (di != 0 && dj != 0 ? diagonal : straight);
        if (candidate < cost[next]) {
          cost[next] = candidate;
          parent[next] = static_cast<std::int64_t>(current);
          open.push({candidate + heuristic(ni, nj), next});
        }
      }
  }
  if (!closed[goal_id]) return std::nullopt;

  std::vector<Vec2> cells_path;
  for (std::int64_t c = parent[goal_id]; c >= 0 && static_cast<std::size_t>(c) != start_id; c = parent[c]) {
    const auto index = static_cast<std::size_t>(c);
    cells_path.push_back(grid.centre_of(static_cast<int>(index % static_cast<std::size_t>(width)),
                                        static_cast<int>(index / static_cast<std::size_t>(width))));
  }
  std::vector<Vec2> raw{from};
  raw.insert(raw.end(), cells_path.rbegin(), cells_path.rend());
  raw.push_back(to);

  // String pulling: from each anchor, jump to the farthest vertex still in sight.
  GridPath path;
  path.points.push_back(from);
  std::size_t anchor = 0;
  while (anchor + 1 < raw.size()) {
    std::size_t reach = anchor + 1;
    while (reach + 1 < raw.size() && line_of_sight(grid, raw[anchor], raw[reach + 1], min_clearance)) ++reach;
    path.points.push_back(raw[reach]);
    path.length += norm(raw[reach] - raw[anchor]);
    anchor = reach;
  }
  return path;
}

}  // namespace fuzzynav::sim
