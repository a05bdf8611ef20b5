// SPDX-License-Identifier: GPL-3.0-or-later
#include "nav/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "nav/state.hpp"

namespace fuzzynav::nav {

namespace {

struct Shape {
  Point origin;
  int width = 0;
  int height = 0;
};

Shape shape_of(Point min_corner, Point max_corner, double resolution) {
  if (!(resolution > 0.0) || !std::isfinite(min_corner.x) || !std::isfinite(min_corner.y) ||
      !std::isfinite(max_corner.x) || !std::isfinite(max_corner.y))
    throw std::invalid_argument("the map needs a finite box and a positive resolution");
  const double w = std::ceil((max_corner.x - min_corner.x) / resolution);
  const double h = std::ceil((max_corner.y - min_corner.y) / resolution);
  const double cells = std::max(w, 1.0) * std::max(h, 1.0);
  if (!(cells <= static_cast<double>(kMaxMapCells)))
    throw std::invalid_argument("the map would have " + std::to_string(static_cast<long long>(cells)) +
                                " cells (" + std::to_string(static_cast<long long>(w)) + " x " +
                                std::to_string(static_cast<long long>(h)) + "), more than the limit of " +
                                std::to_string(kMaxMapCells) +
                                ": give the map a coarser resolution or a "
                                "smaller margin");
  return {min_corner, std::max(1, static_cast<int>(w)), std::max(1, static_cast<int>(h))};
}

int reach_cells(double inflation, double clearance, double resolution) {
  return std::max(1, static_cast<int>(std::ceil((inflation + clearance) / resolution)) + 1);
}

}  // namespace

double default_inflation(const Footprint& footprint, double resolution) {
  return footprint.half_width + 0.5 * std::sqrt(2.0) * resolution + 0.02;
}

OccupancyGrid::OccupancyGrid(const MapSpec& spec, Point min_corner, Point max_corner, double inflation,
                             double clearance_weight)
    : spec_(spec),
      resolution_(spec.resolution),
      inflation_(inflation),
      clearance_weight_(clearance_weight),
      distances_(shape_of(min_corner, max_corner, spec.resolution).width,
                 shape_of(min_corner, max_corner, spec.resolution).height,
                 reach_cells(inflation, spec.clearance, spec.resolution)) {
  const Shape shape = shape_of(min_corner, max_corner, spec.resolution);
  origin_ = shape.origin;
  width_ = shape.width;
  height_ = shape.height;
  const std::size_t cells = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  log_odds_.assign(cells, 0.0f);
  occupied_.assign(cells, 0);
  known_.assign(cells, 0);
  goal_.assign(cells, 0);
  flipped_.assign(cells, 0);
  miss_stamp_.assign(cells, 0);
  hit_stamp_.assign(cells, 0);
  flips_.reserve(cells);
  cost_.assign(cells, 1.0f);
  changed_costs_.reserve(cells);
}

std::int32_t OccupancyGrid::cell_of(Point p) const {
  const double gx = (p.x - origin_.x) / resolution_, gy = (p.y - origin_.y) / resolution_;
  if (!(gx >= 0.0) || !(gy >= 0.0) || gx >= width_ || gy >= height_) return -1;
  return static_cast<std::int32_t>(gy) * width_ + static_cast<std::int32_t>(gx);
}

Point OccupancyGrid::centre(std::int32_t cell) const {
  return {origin_.x + (column(cell) + 0.5) * resolution_, origin_.y + (row(cell) + 0.5) * resolution_};
}

double OccupancyGrid::clearance(std::int32_t cell) const { return distances_.distance(cell) * resolution_; }

void OccupancyGrid::set_goal_region(Point target, double radius) {
  std::fill(goal_.begin(), goal_.end(), 0);
  const int reach = static_cast<int>(std::ceil(radius / resolution_)) + 1;
  const std::int32_t centre_cell = cell_of(target);
  const int ci = centre_cell >= 0 ? column(centre_cell)
                                  : static_cast<int>(std::floor((target.x - origin_.x) / resolution_));
  const int cj = centre_cell >= 0 ? row(centre_cell)
                                  : static_cast<int>(std::floor((target.y - origin_.y) / resolution_));
  for (int j = cj - reach; j <= cj + reach; ++j)
    for (int i = ci - reach; i <= ci + reach; ++i) {
      if (i < 0 || j < 0 || i >= width_ || j >= height_) continue;
      const std::int32_t cell = j * width_ + i;
      if (distance(centre(cell), target) <= radius) goal_[static_cast<std::size_t>(cell)] = 1;
    }
  // A target smaller than a cell still has its own cell.
  if (centre_cell >= 0) goal_[static_cast<std::size_t>(centre_cell)] = 1;
  for (std::size_t c = 0; c < cost_.size(); ++c) cost_[c] = cost_from_distance(static_cast<std::int32_t>(c));
}

void OccupancyGrid::observe(std::int32_t cell, float delta, bool is_hit) {
  const std::size_t c = static_cast<std::size_t>(cell);
  std::uint32_t& stamp = is_hit ? hit_stamp_[c] : miss_stamp_[c];
  if (stamp == batch_) return;  // one update of each kind per cell and batch of rays
  stamp = batch_;
  if (!known_[c]) {
    known_[c] = 1;
    ++known_count_;
  }
  float& l = log_odds_[c];
  l = std::clamp(l + delta, static_cast<float>(spec_.min_log_odds), static_cast<float>(spec_.max_log_odds));
  mark(cell, l > static_cast<float>(spec_.occupied));
}

void OccupancyGrid::mark(std::int32_t cell, bool occupied) {
  const std::size_t c = static_cast<std::size_t>(cell);
  const std::uint8_t now = occupied ? 1 : 0;
  if (now == occupied_[c]) return;
  occupied_[c] = now;
  occupied_count_ += now ? 1 : -1;
  if (!flipped_[c]) {  // queued once for the next commit
    flipped_[c] = 1;
    flips_.push_back(cell);
  }
}

void OccupancyGrid::set_occupied(std::int32_t cell, bool occupied) {
  const std::size_t c = static_cast<std::size_t>(cell);
  if (!known_[c]) {
    known_[c] = 1;
    ++known_count_;
  }
  log_odds_[c] = static_cast<float>(occupied ? spec_.max_log_odds : spec_.min_log_odds);
  mark(cell, occupied);
}

void OccupancyGrid::integrate_ray(Point from, double angle, double range, bool hit, double max_length) {
  // Amanatides & Woo, "A fast voxel traversal algorithm for ray tracing" (Eurographics 1987).
  const std::int32_t start = cell_of(from);
  if (start < 0 || !std::isfinite(range) || !(range >= 0.0) || !std::isfinite(angle)) return;
  const double length =
      hit ? range + 0.5 * resolution_ : std::min(range, max_length > 0.0 ? max_length : range);
  const double dx = std::cos(angle), dy = std::sin(angle);
  const double gx = (from.x - origin_.x) / resolution_, gy = (from.y - origin_.y) / resolution_;
  const double ex = gx + dx * length / resolution_, ey = gy + dy * length / resolution_;
  int i = column(start), j = row(start);
  const int end_i = static_cast<int>(std::floor(ex)), end_j = static_cast<int>(std::floor(ey));
  const int step_i = dx > 0.0 ? 1 : -1, step_j = dy > 0.0 ? 1 : -1;
  constexpr double kHuge = 1e300;
  const double delta_i = dx != 0.0 ? std::abs(1.0 / dx) : kHuge;
  const double delta_j = dy != 0.0 ? std::abs(1.0 / dy) : kHuge;
  double next_i = dx != 0.0 ? (dx > 0.0 ? (i + 1 - gx) : (gx - i)) * delta_i : kHuge;
  double next_j = dy != 0.0 ? (dy > 0.0 ? (j + 1 - gy) : (gy - j)) * delta_j : kHuge;
  const int steps = std::abs(end_i - i) + std::abs(end_j - j);
  const float miss = static_cast<float>(spec_.miss), hit_delta = static_cast<float>(spec_.hit);
  for (int n = 0;; ++n) {
    const std::int32_t cell = j * width_ + i;
    const bool last = (i == end_i && j == end_j) || n >= steps;
    if (last) {
      observe(cell, hit ? hit_delta : miss, hit);
      return;
    }
    observe(cell, miss, false);
    if (next_i < next_j) {
      i += step_i;
      next_i += delta_i;
    } else {
      j += step_j;
      next_j += delta_j;
    }
    if (i < 0 || j < 0 || i >= width_ || j >= height_) return;
  }
}

void OccupancyGrid::integrate(const Pose& pose, std::span<const RayReading> rays, double max_length) {
  const Point from = pose.position();
  for (const RayReading& ray : rays)
    integrate_ray(from, pose.heading + ray.angle, ray.range, ray.hit, max_length);
  ++batch_;
  if (batch_ == 0) {  // wrapped after 4 billion batches: stamps start again
    std::fill(miss_stamp_.begin(), miss_stamp_.end(), 0);
    std::fill(hit_stamp_.begin(), hit_stamp_.end(), 0);
    batch_ = 1;
  }
}

float OccupancyGrid::cost_from_distance(std::int32_t cell) const {
  const std::size_t c = static_cast<std::size_t>(cell);
  if (occupied_[c]) return kBlocked;
  const double d = clearance(cell);
  if (d < inflation_) {
    if (!goal_[c]) return kBlocked;
    return static_cast<float>(1.0 + clearance_weight_);
  }
  const double band = spec_.clearance;
  if (band > 0.0 && d < inflation_ + band) {
    const double x = (inflation_ + band - d) / band;
    return static_cast<float>(1.0 + clearance_weight_ * x * x);
  }
  return 1.0f;
}

void OccupancyGrid::commit() {
  ++batch_;           // the rays since the last commit were one batch
  if (batch_ == 0) {  // wrapped after 4 billion batches: stamps start again
    std::fill(miss_stamp_.begin(), miss_stamp_.end(), 0);
    std::fill(hit_stamp_.begin(), hit_stamp_.end(), 0);
    batch_ = 1;
  }
  changed_costs_.clear();
  for (std::int32_t cell : flips_) {
    flipped_[static_cast<std::size_t>(cell)] = 0;
    if (occupied_[static_cast<std::size_t>(cell)])
      distances_.set_obstacle(cell);
    else
      distances_.remove_obstacle(cell);
  }
  flips_.clear();
  distances_.update();
  for (std::int32_t cell : distances_.changed()) {
    const float now = cost_from_distance(cell);
    float& stored = cost_[static_cast<std::size_t>(cell)];
    if (now != stored) {
      stored = now;
      changed_costs_.push_back(cell);
    }
  }
}

}  // namespace fuzzynav::nav
