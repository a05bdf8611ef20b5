// SPDX-License-Identifier: GPL-3.0-or-later
// An incrementally updated Euclidean distance transform of a grid's obstacle cells, bounded at
// `max_distance` cells: the dynamic brushfire of Lau, Sprunk and Burgard, "Improved updating of
// Euclidean distance maps and Voronoi diagrams" (IROS 2010). Each cell keeps its nearest
// obstacle cell; adding an obstacle sends a lowering wave out from it, removing one a raising
// wave that clears the cells it was nearest to, after which the obstacles around refill them.
// The cost of an update is proportional to the cells whose distance changes.
//
// Distances are between cell centres, in cells (squared integers internally, exact). Cells
// farther than `max_distance` from every obstacle read as "far". Sized once: no allocation
// after construction.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "nav/detail/indexed_heap.hpp"

namespace fuzzynav::nav {

class DistanceMap {
 public:
  static constexpr std::int32_t kFar = INT32_MAX;  // squared distance of a cell beyond max_distance

  DistanceMap(int width, int height, int max_distance);

  int width() const { return width_; }
  int height() const { return height_; }
  int max_distance() const { return max_distance_; }

  // Marks a cell as an obstacle or no longer one (a no-op when it already is / is not); the
  // distances follow at the next update().
  void set_obstacle(std::int32_t cell);
  void remove_obstacle(std::int32_t cell);
  bool is_obstacle(std::int32_t cell) const { return obstacle_[static_cast<std::size_t>(cell)] != 0; }

  // Propagates every change since the last update. The cells whose distance changed are then in
  // changed() (each once) until the next update.
  void update();
  std::span<const std::int32_t> changed() const { return changed_; }

  // Squared distance in cells to the nearest obstacle cell (kFar beyond max_distance).
  std::int32_t squared_distance(std::int32_t cell) const { return squared_[static_cast<std::size_t>(cell)]; }
  // The same in cells (infinity beyond max_distance).
  double distance(std::int32_t cell) const;

 private:
  void note_changed(std::int32_t cell);
  void raise(std::int32_t cell);
  void lower(std::int32_t cell);

  int width_;
  int height_;
  int max_distance_;
  std::int32_t max_squared_;
  std::vector<std::uint8_t> obstacle_;
  std::vector<std::int32_t> squared_;
  std::vector<std::int32_t> nearest_;  // the nearest obstacle cell, or -1
  std::vector<std::uint8_t> to_raise_;
  std::vector<std::int32_t> before_;  // squared distance when the cell was first touched
  std::vector<std::uint8_t> in_pending_;
  std::vector<std::int32_t> pending_;  // cells touched since the last update, each once
  std::vector<std::int32_t> changed_;  // cells whose distance the last update changed
  detail::IndexedHeap<std::int32_t> open_;
};

}  // namespace fuzzynav::nav
