// SPDX-License-Identifier: GPL-3.0-or-later
// The maze generator: a rows x cols grid of square cells `corridor_width` wide, carved into a
// perfect maze (exactly one route between any two cells) by a randomised depth-first search (the
// "recursive backtracker", run with an explicit stack), then "braided": each dead end is opened
// into a neighbour with probability `braid`, which adds loops and removes the dead ends a
// reactive navigator gets trapped in. Walls are zero-thickness polylines on the cell edges,
// collinear edges merged into one wall. Start: the centre of the south-west cell, facing its
// way out; target: the centre of the north-east cell.
#include <numbers>
#include <queue>

#include "sim/detail/generate_internal.hpp"

namespace fuzzynav::sim::detail {
namespace {

struct Maze {
  int rows = 0, cols = 0;
  std::vector<std::uint8_t> east;   // east[r * cols + c]: wall between (r, c) and (r, c + 1)
  std::vector<std::uint8_t> north;  // north[r * cols + c]: wall between (r, c) and (r + 1, c)

  int id(int r, int c) const { return r * cols + c; }
  bool inside(int r, int c) const { return r >= 0 && c >= 0 && r < rows && c < cols; }
  // The wall between a cell and its neighbour in direction d (0 N, 1 E, 2 S, 3 W).
  std::uint8_t& wall(int r, int c, int d) {
    switch (d) {
      case 0:
        return north[id(r, c)];
      case 1:
        return east[id(r, c)];
      case 2:
        return north[id(r - 1, c)];
      default:
        return east[id(r, c - 1)];
    }
  }
  int open_sides(int r, int c) {
    int count = 0;
    for (int d = 0; d < 4; ++d)
      if (inside(r + kDr[d], c + kDc[d]) && !wall(r, c, d)) ++count;
    return count;
  }
  static constexpr int kDr[4] = {1, 0, -1, 0};
  static constexpr int kDc[4] = {0, 1, 0, -1};
};

void carve(Maze& maze, Random& random) {
  std::vector<std::uint8_t> visited(static_cast<std::size_t>(maze.rows * maze.cols), 0);
  std::vector<std::pair<int, int>> stack{{0, 0}};
  visited[0] = 1;
  while (!stack.empty()) {
    const auto [r, c] = stack.back();
    int options[4];
    int count = 0;
    for (int d = 0; d < 4; ++d) {
      const int nr = r + Maze::kDr[d], nc = c + Maze::kDc[d];
      if (maze.inside(nr, nc) && !visited[maze.id(nr, nc)]) options[count++] = d;
    }
    if (count == 0) {
      stack.pop_back();
      continue;
    }
    const int d = options[uniform_index(random, count)];
    maze.wall(r, c, d) = 0;
    const int nr = r + Maze::kDr[d], nc = c + Maze::kDc[d];
    visited[maze.id(nr, nc)] = 1;
    stack.push_back({nr, nc});
  }
}

void braid(Maze& maze, Random& random, double fraction) {
  if (fraction <= 0.0) return;
  for (int r = 0; r < maze.rows; ++r)
    for (int c = 0; c < maze.cols; ++c) {
      if (maze.open_sides(r, c) != 1) continue;
      if (!(random.uniform() < fraction)) continue;
      int options[4];
      int count = 0;
      for (int d = 0; d < 4; ++d)
        if (maze.inside(r + Maze::kDr[d], c + Maze::kDc[d]) && maze.wall(r, c, d)) options[count++] = d;
      if (count > 0) maze.wall(r, c, options[uniform_index(random, count)]) = 0;
    }
}

// The direction (0 N, 1 E, 2 S, 3 W) of the first step from (0, 0) on the route to the target.
int first_step(Maze& maze) {
  const int target = maze.id(maze.rows - 1, maze.cols - 1);
  std::vector<int> towards(static_cast<std::size_t>(maze.rows * maze.cols), -1);  // direction to the target
  std::queue<std::pair<int, int>> queue;
  queue.push({maze.rows - 1, maze.cols - 1});
  towards[target] = 4;
  while (!queue.empty()) {
    const auto [r, c] = queue.front();
    queue.pop();
    for (int d = 0; d < 4; ++d) {
      const int nr = r + Maze::kDr[d], nc = c + Maze::kDc[d];
      if (!maze.inside(nr, nc) || maze.wall(r, c, d) || towards[maze.id(nr, nc)] >= 0) continue;
      towards[maze.id(nr, nc)] = (d + 2) % 4;  // from the neighbour back towards (r, c)
      queue.push({nr, nc});
    }
  }
  return towards[0] >= 0 && towards[0] < 4 ? towards[0] : 1;
}

}  // namespace

std::optional<std::string> maze_settings_conflict(const SettingValues& settings) {
  const double w = settings["corridor_width"];
  if (w < settings["min_gap"])
    return "a maze's corridor_width (" + format_setting(w) + " m) must be at least min_gap (" +
           format_setting(settings["min_gap"]) + " m)";
  if (settings.integer("rows") * settings.integer("cols") < 2)
    return "a maze needs at least two cells (rows x cols >= 2)";
  return std::nullopt;
}

Candidate maze_candidate(Random& random, const SettingValues& settings) {
  if (const auto conflict = maze_settings_conflict(settings)) throw GeneratorError(*conflict);
  Maze maze;
  maze.rows = settings.integer("rows");
  maze.cols = settings.integer("cols");
  const double w = settings["corridor_width"];
  maze.east.assign(static_cast<std::size_t>(maze.rows * maze.cols), 1);
  maze.north.assign(static_cast<std::size_t>(maze.rows * maze.cols), 1);
  carve(maze, random);
  braid(maze, random, settings["braid"]);

  Candidate candidate;
  const double width = to_mm(maze.cols * w), height = to_mm(maze.rows * w);
  candidate.walls.push_back({{{0.0, 0.0}, {width, 0.0}, {width, height}, {0.0, height}}, true});
  // Interior walls: runs of consecutive edges on each grid line, one straight wall per run.
  for (int r = 1; r < maze.rows; ++r)
    for (int c = 0; c < maze.cols;) {
      if (!maze.north[maze.id(r - 1, c)]) {
        ++c;
        continue;
      }
      const int from = c;
      while (c < maze.cols && maze.north[maze.id(r - 1, c)]) ++c;
      candidate.walls.push_back({{{to_mm(from * w), to_mm(r * w)}, {to_mm(c * w), to_mm(r * w)}}, false});
    }
  for (int c = 1; c < maze.cols; ++c)
    for (int r = 0; r < maze.rows;) {
      if (!maze.east[maze.id(r, c - 1)]) {
        ++r;
        continue;
      }
      const int from = r;
      while (r < maze.rows && maze.east[maze.id(r, c - 1)]) ++r;
      candidate.walls.push_back({{{to_mm(c * w), to_mm(from * w)}, {to_mm(c * w), to_mm(r * w)}}, false});
    }
  constexpr double kHeadings[4] = {std::numbers::pi / 2, 0.0, -std::numbers::pi / 2, std::numbers::pi};
  candidate.start = {to_mm(0.5 * w), to_mm(0.5 * w), kHeadings[first_step(maze)]};
  candidate.target = {to_mm((maze.cols - 0.5) * w), to_mm((maze.rows - 0.5) * w)};
  candidate.description = "maze of " + std::to_string(maze.rows) + " x " + std::to_string(maze.cols) +
                          " cells, corridors " + format_setting(w) + " m, braid " +
                          format_setting(settings["braid"]);
  return candidate;
}

}  // namespace fuzzynav::sim::detail
