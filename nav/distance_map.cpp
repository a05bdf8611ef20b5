// SPDX-License-Identifier: GPL-3.0-or-later
#include "nav/distance_map.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace fuzzynav::nav {

namespace {
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
}  // namespace

DistanceMap::DistanceMap(int width, int height, int max_distance)
    : width_(width),
      height_(height),
      max_distance_(max_distance),
      max_squared_(max_distance * max_distance),
      open_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
  if (width <= 0 || height <= 0 || max_distance < 1 || max_distance > 10000)
    throw std::invalid_argument(
        "a distance map needs a positive size and a maximum distance of 1-10000 cells");
  const std::size_t cells = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  cells_.assign(cells, Cell{});
  pending_.reserve(cells);
  changed_.reserve(cells);
}

double DistanceMap::distance(std::int32_t cell) const {
  const std::int32_t s = cells_[static_cast<std::size_t>(cell)].squared;
  return s == kFar ? std::numeric_limits<double>::infinity() : std::sqrt(static_cast<double>(s));
}

// The private helpers of the hot loops are defined `inline` here: the library is compiled
// position-independent, and GCC does not inline a function another module could interpose.
inline void DistanceMap::note_changed(std::int32_t cell) {
  Cell& c = cells_[static_cast<std::size_t>(cell)];
  if (c.in_pending) return;
  c.in_pending = 1;
  c.before = c.squared;
  pending_.push_back(cell);
}

void DistanceMap::set_obstacle(std::int32_t cell) {
  Cell& c = cells_[static_cast<std::size_t>(cell)];
  if (c.obstacle) return;
  c.obstacle = 1;
  note_changed(cell);
  c.squared = 0;
  c.nearest = cell;
  c.to_raise = 0;
  open_.push(cell, 0);
}

void DistanceMap::remove_obstacle(std::int32_t cell) {
  Cell& c = cells_[static_cast<std::size_t>(cell)];
  if (!c.obstacle) return;
  c.obstacle = 0;
  note_changed(cell);
  c.squared = kFar;
  c.nearest = -1;
  c.to_raise = 1;
  open_.push(cell, 0);
}

inline void DistanceMap::raise(std::int32_t cell, int x, int y) {
  for (int k = 0; k < 8; ++k) {
    const int nx = x + kDx[k], ny = y + kDy[k];
    if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
    const std::int32_t n = ny * width_ + nx;
    Cell& m = cells_[static_cast<std::size_t>(n)];
    if (m.nearest < 0 || m.to_raise) continue;
    open_.push(n, m.squared);
    if (!cells_[static_cast<std::size_t>(m.nearest)].obstacle) {
      // Its obstacle is gone: clear it and raise on from it.
      note_changed(n);
      m.squared = kFar;
      m.nearest = -1;
      m.to_raise = 1;
    }
  }
  cells_[static_cast<std::size_t>(cell)].to_raise = 0;
}

inline void DistanceMap::lower(std::int32_t cell, int x, int y) {
  const std::int32_t source = cells_[static_cast<std::size_t>(cell)].nearest;
  const int sx = source % width_, sy = source / width_;
  for (int k = 0; k < 8; ++k) {
    const int nx = x + kDx[k], ny = y + kDy[k];
    if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
    const std::int32_t n = ny * width_ + nx;
    Cell& m = cells_[static_cast<std::size_t>(n)];
    if (m.to_raise) continue;
    const std::int32_t d = (nx - sx) * (nx - sx) + (ny - sy) * (ny - sy);
    if (d > max_squared_ || d >= m.squared) continue;
    note_changed(n);
    m.squared = d;
    m.nearest = source;
    open_.push(n, d);
  }
}

void DistanceMap::update() {
  while (!open_.empty()) {
    const std::int32_t cell = open_.pop();
    const Cell& c = cells_[static_cast<std::size_t>(cell)];
    if (c.to_raise)
      raise(cell, cell % width_, cell / width_);
    else if (c.nearest >= 0 && cells_[static_cast<std::size_t>(c.nearest)].obstacle)
      lower(cell, cell % width_, cell / width_);
  }
  changed_.clear();
  for (std::int32_t cell : pending_) {
    Cell& c = cells_[static_cast<std::size_t>(cell)];
    c.in_pending = 0;
    if (c.before != c.squared) changed_.push_back(cell);
  }
  pending_.clear();
}

}  // namespace fuzzynav::nav
