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
  obstacle_.assign(cells, 0);
  squared_.assign(cells, kFar);
  nearest_.assign(cells, -1);
  to_raise_.assign(cells, 0);
  before_.assign(cells, kFar);
  in_pending_.assign(cells, 0);
  pending_.reserve(cells);
  changed_.reserve(cells);
}

double DistanceMap::distance(std::int32_t cell) const {
  const std::int32_t s = squared_[static_cast<std::size_t>(cell)];
  return s == kFar ? std::numeric_limits<double>::infinity() : std::sqrt(static_cast<double>(s));
}

void DistanceMap::note_changed(std::int32_t cell) {
  const std::size_t c = static_cast<std::size_t>(cell);
  if (in_pending_[c]) return;
  in_pending_[c] = 1;
  before_[c] = squared_[c];
  pending_.push_back(cell);
}

void DistanceMap::set_obstacle(std::int32_t cell) {
  const std::size_t c = static_cast<std::size_t>(cell);
  if (obstacle_[c]) return;
  obstacle_[c] = 1;
  note_changed(cell);
  squared_[c] = 0;
  nearest_[c] = cell;
  to_raise_[c] = 0;
  open_.push(cell, 0);
}

void DistanceMap::remove_obstacle(std::int32_t cell) {
  const std::size_t c = static_cast<std::size_t>(cell);
  if (!obstacle_[c]) return;
  obstacle_[c] = 0;
  note_changed(cell);
  squared_[c] = kFar;
  nearest_[c] = -1;
  to_raise_[c] = 1;
  open_.push(cell, 0);
}

void DistanceMap::raise(std::int32_t cell) {
  const int x = cell % width_, y = cell / width_;
  for (int k = 0; k < 8; ++k) {
    const int nx = x + kDx[k], ny = y + kDy[k];
    if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
    const std::int32_t n = ny * width_ + nx;
    const std::size_t ni = static_cast<std::size_t>(n);
    if (nearest_[ni] < 0 || to_raise_[ni]) continue;
    open_.push(n, squared_[ni]);
    if (!obstacle_[static_cast<std::size_t>(nearest_[ni])]) {
      // Its obstacle is gone: clear it and raise on from it.
      note_changed(n);
      squared_[ni] = kFar;
      nearest_[ni] = -1;
      to_raise_[ni] = 1;
    }
  }
  to_raise_[static_cast<std::size_t>(cell)] = 0;
}

void DistanceMap::lower(std::int32_t cell) {
  const std::int32_t source = nearest_[static_cast<std::size_t>(cell)];
  const int sx = source % width_, sy = source / width_;
  const int x = cell % width_, y = cell / width_;
  for (int k = 0; k < 8; ++k) {
    const int nx = x + kDx[k], ny = y + kDy[k];
    if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
    const std::int32_t n = ny * width_ + nx;
    const std::size_t ni = static_cast<std::size_t>(n);
    if (to_raise_[ni]) continue;
    const std::int32_t d = (nx - sx) * (nx - sx) + (ny - sy) * (ny - sy);
    if (d > max_squared_ || d >= squared_[ni]) continue;
    note_changed(n);
    squared_[ni] = d;
    nearest_[ni] = source;
    open_.push(n, d);
  }
}

void DistanceMap::update() {
  while (!open_.empty()) {
    const std::int32_t cell = open_.pop();
    const std::size_t c = static_cast<std::size_t>(cell);
    if (to_raise_[c])
      raise(cell);
    else if (nearest_[c] >= 0 && obstacle_[static_cast<std::size_t>(nearest_[c])])
      lower(cell);
  }
  changed_.clear();
  for (std::int32_t cell : pending_) {
    const std::size_t c = static_cast<std::size_t>(cell);
    in_pending_[c] = 0;
    if (before_[c] != squared_[c]) changed_.push_back(cell);
  }
  pending_.clear();
}

}  // namespace fuzzynav::nav
