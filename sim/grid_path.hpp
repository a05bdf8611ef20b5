// SPDX-License-Identifier: GPL-3.0-or-later
// Shortest paths through a scenario's world on a grid: the clearance field (distance from each
// cell centre to the nearest wall or obstacle), reachability by flood fill and the shortest path
// of a disc of a given radius (A* on the grid inflated by that radius, then shortened by line of
// sight). The benchmark generators use it to check that a world is solvable and to store its
// optimal path length, the BARN score's reference (docs/benchmarks.md).
//
// Everything here is plain arithmetic on doubles in a fixed order, so a given scenario gives the
// same grid, the same path and the same length on every platform.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "sim/geometry.hpp"
#include "sim/scenario.hpp"

namespace fuzzynav::sim {

// A square grid over a rectangle of the world; cell (i, j) has its centre at
// origin + ((i + 0.5) * resolution, (j + 0.5) * resolution). Each cell holds the distance from
// its centre to the nearest wall or obstacle outline, 0 inside a solid obstacle (rectangle,
// circle, polygon; walls are outlines, not solids), capped at `max_distance`. Cells outside the
// grid count as blocked: a path never leaves the rectangle.
class ClearanceGrid {
 public:
  // The grid over the bounding box of the scenario's walls, obstacles, start and target,
  // widened by `margin` on every side. Throws std::invalid_argument for a non-positive resolution,
  // an empty region, or more than 4 million cells.
  ClearanceGrid(const Scenario& scenario, double resolution, double max_distance, double margin = 0.5);
  ClearanceGrid(const std::vector<Wall>& walls, const std::vector<Obstacle>& obstacles, Bounds region,
                double resolution, double max_distance);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  double max_distance() const { return max_distance_; }
  Vec2 origin() const { return origin_; }

  double at(int i, int j) const { return clearance_[index(i, j)]; }
  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }
  // The cell holding `point`, or nullopt outside the grid.
  std::optional<std::pair<int, int>> cell_of(Vec2 point) const;
  Vec2 centre_of(int i, int j) const;
  // The clearance of the cell holding `point` (0 outside the grid).
  double clearance_at(Vec2 point) const;

 private:
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(i);
  }
  void build(const std::vector<Wall>& walls, const std::vector<Obstacle>& obstacles);
  void stamp_segment(Vec2 a, Vec2 b);
  void stamp_circle(Vec2 centre, double radius);
  void stamp_rectangle(const RectangleObstacle& rectangle);
  void fill_polygon(const std::vector<Vec2>& polygon);

  Vec2 origin_;
  double resolution_ = 0.05;
  double max_distance_ = 1.0;
  int width_ = 0;
  int height_ = 0;
  std::vector<float> clearance_;
};

// Whether `to` can be reached from `from` through cells whose clearance is at least
// `min_clearance` (4-connected flood fill). False when either end's cell is not such a cell.
bool grid_reachable(const ClearanceGrid& grid, Vec2 from, Vec2 to, double min_clearance);

struct GridPath {
  std::vector<Vec2> points;  // from `from` to `to`, the turning points in between
  double length = 0.0;       // m
};

// The shortest path from `from` to `to` through cells whose clearance is at least
// `min_clearance`: A* on the 8-connected grid (no corner cutting), then shortened greedily to the
// farthest visible vertex (line of sight sampled every quarter cell), which removes the grid's
// zig-zags. Accurate to about a cell per turn. nullopt when there is no such path.
std::optional<GridPath> grid_shortest_path(const ClearanceGrid& grid, Vec2 from, Vec2 to,
                                           double min_clearance);

}  // namespace fuzzynav::sim
