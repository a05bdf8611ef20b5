// SPDX-License-Identifier: GPL-3.0-or-later
// The online map: an occupancy grid in log-odds (Thrun, Burgard, Fox, Probabilistic Robotics,
// 2005, ch. 9; Moravec & Elfes 1985), built while driving from range readings taken at the pose
// the navigator is given (so localisation noise blurs it, as it would a real robot's map).
//
// A ray lowers the log-odds of every cell it crosses before its end by `miss` and raises its
// end cell by `hit` (a ray that hits nothing only lowers), each cell at most once per batch of
// rays. Hits are placed half a cell beyond the measured surface, so that rays grazing a wall do
// not clear the wall's own cells. A cell is occupied above `occupied`. The occupied cells feed
// an incremental distance transform (nav/distance_map.hpp), from which every cell gets its
// planning cost per metre: blocked (infinite) within `inflation` of an occupied cell (the
// robot's half width plus a margin: its reference point cannot be there), 1 + weight * ((edge
// - d) / clearance)^2 within `clearance` beyond that, 1 elsewhere; unknown cells are free (the
// freespace assumption). Cells in the goal disc are never blocked by inflation, only by being
// occupied, so that a target near a wall stays reachable.
//
// The grid covers a box around the start and the target, `margin` beyond both; the world
// outside it counts as blocked. Sized once: nothing allocates after construction.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "nav/distance_map.hpp"
#include "nav/geometry.hpp"
#include "nav/navigator.hpp"

namespace fuzzynav::nav {

struct RayReading;

inline constexpr std::size_t kMaxMapCells = 4'000'000;
inline constexpr float kBlocked = std::numeric_limits<float>::infinity();

// The default inflation: the footprint's half width, plus half a cell's diagonal (a wall
// surface lies anywhere in its occupied cell), plus 2 cm.
double default_inflation(const Footprint& footprint, double resolution);

class OccupancyGrid {
 public:
  // The grid over [min_corner, max_corner] (widened to whole cells). Throws
  // std::invalid_argument when it would have more than kMaxMapCells cells.
  OccupancyGrid(const MapSpec& spec, Point min_corner, Point max_corner, double inflation,
                double clearance_weight);

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t cell_count() const { return log_odds_.size(); }
  double resolution() const { return resolution_; }
  Point origin() const { return origin_; }
  double inflation() const { return inflation_; }

  // The cell holding `point`, or -1 outside the grid.
  std::int32_t cell_of(Point point) const;
  Point centre(std::int32_t cell) const;
  int column(std::int32_t cell) const { return cell % width_; }
  int row(std::int32_t cell) const { return cell / width_; }

  // Cells whose centre lies within `radius` of `target`: never blocked by inflation.
  void set_goal_region(Point target, double radius);
  bool in_goal(std::int32_t cell) const { return goal_[static_cast<std::size_t>(cell)] != 0; }

  // Integrates rays taken at `pose` (body-frame angles). Rays that hit nothing clear up to
  // `max_length` (or their range, when shorter). Call commit() after the batch: the rays between
  // two commits update each cell at most once with a miss and once with a hit.
  void integrate(const Pose& pose, std::span<const RayReading> rays, double max_length);
  // A single ray from `from` along the world angle `angle`.
  void integrate_ray(Point from, double angle, double range, bool hit, double max_length);
  // Propagates the occupancy changes of the rays since the last commit: the distance transform
  // and the costs. The cells whose cost changed are then in changed_costs() until the next commit.
  void commit();
  std::span<const std::int32_t> changed_costs() const { return changed_costs_; }

  float cost(std::int32_t cell) const { return cost_[static_cast<std::size_t>(cell)]; }
  bool blocked(std::int32_t cell) const { return cost_[static_cast<std::size_t>(cell)] == kBlocked; }
  bool occupied(std::int32_t cell) const { return occupied_[static_cast<std::size_t>(cell)] != 0; }
  bool known(std::int32_t cell) const { return known_[static_cast<std::size_t>(cell)] != 0; }
  float log_odds(std::int32_t cell) const { return log_odds_[static_cast<std::size_t>(cell)]; }
  // Metres from the cell's centre to the nearest occupied cell's centre (infinity beyond the
  // distance transform's reach, inflation + clearance).
  double clearance(std::int32_t cell) const;
  long known_cells() const { return known_count_; }
  long occupied_cells() const { return occupied_count_; }

  // Marks a cell as observed occupied (or free) outright, as a saturated reading would: for tests
  // and for known maps. Call commit() afterwards.
  void set_occupied(std::int32_t cell, bool occupied);

 private:
  void observe(std::int32_t cell, float delta, bool is_hit);
  void mark(std::int32_t cell, bool occupied);  // the cell's occupied flag; a change is queued
  float cost_from_distance(std::int32_t cell) const;

  MapSpec spec_;
  double resolution_;
  Point origin_;
  int width_ = 0;
  int height_ = 0;
  double inflation_;
  double clearance_weight_;
  std::vector<float> log_odds_;
  std::vector<std::uint8_t> occupied_;
  std::vector<std::uint8_t> known_;
  std::vector<std::uint8_t> goal_;
  std::vector<std::uint8_t> flipped_;  // queued in flips_
  std::vector<std::uint32_t> miss_stamp_;
  std::vector<std::uint32_t> hit_stamp_;
  std::uint32_t batch_ = 1;
  std::vector<std::int32_t> flips_;
  std::vector<float> cost_;
  std::vector<std::int32_t> changed_costs_;
  DistanceMap distances_;
  long known_count_ = 0;
  long occupied_count_ = 0;
};

}  // namespace fuzzynav::nav
