// SPDX-License-Identifier: GPL-3.0-or-later
// The BARN-style generator, after Perille, Truong, Xiao and Stone, "Benchmarking Metric Ground
// Navigation" (IEEE SSRR 2020): an obstacle field of rows x cols square cells, each filled at
// random with probability `fill`, then smoothed by a cellular automaton for `smooth` iterations
// (a cell becomes filled when at least `fill_threshold` of its 8 neighbours are, empty when fewer
// than `clear_threshold` are, else it keeps its state; outside the field counts as empty). The
// filled cells become boxes (runs of cells merged into rectangles). A free strip `margin` deep
// south and north of the field holds the start (facing north) and the target, both on the
// field's centre line; walls enclose everything. BARN orders its 300 worlds by difficulty
// metrics; here the suite states the difficulty of each setting (docs/benchmarks.md).
#include <numbers>

#include "sim/detail/generate_internal.hpp"

namespace fuzzynav::sim::detail {

std::optional<std::string> barn_settings_conflict(const SettingValues& settings) {
  // The start and target sit margin / 2 from the outer wall and must have min_gap / 2 around them.
  const double margin = settings["margin"];
  if (margin < settings["min_gap"] + 2.0 * settings["resolution"])
    return "a barn world's margin (" + format_setting(margin) +
           " m) must exceed min_gap by two grid cells (the start and the target need min_gap / 2 around "
           "them)";
  return std::nullopt;
}

Candidate barn_candidate(Random& random, const SettingValues& settings) {
  if (const auto conflict = barn_settings_conflict(settings)) throw GeneratorError(*conflict);
  const int rows = settings.integer("rows"), cols = settings.integer("cols");
  const double cell = settings["cell"], margin = settings["margin"];
  const int fill_threshold = settings.integer("fill_threshold");
  const int clear_threshold = settings.integer("clear_threshold");

  auto id = [cols](int r, int c) { return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + c; };
  std::vector<std::uint8_t> filled(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  for (std::uint8_t& f : filled) f = random.uniform() < settings["fill"] ? 1 : 0;
  std::vector<std::uint8_t> next(filled.size());
  for (int iteration = 0; iteration < settings.integer("smooth"); ++iteration) {
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        int neighbours = 0;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int nr = r + dr, nc = c + dc;
            if ((dr != 0 || dc != 0) && nr >= 0 && nc >= 0 && nr < rows && nc < cols)
              neighbours += filled[id(nr, nc)];
          }
        next[id(r, c)] = neighbours >= fill_threshold   ? 1
                         : neighbours < clear_threshold ? 0
                                                        : filled[id(r, c)];
      }
    filled.swap(next);
  }

  Candidate candidate;
  const double width = to_mm(cols * cell), height = to_mm(rows * cell + 2.0 * margin);
  candidate.walls.push_back({{{0.0, 0.0}, {width, 0.0}, {width, height}, {0.0, height}}, true});
  // Greedy rectangle cover: the longest run of uncovered filled cells along a row, extended north
  // while the next row has the same run.
  std::vector<std::uint8_t> covered(filled.size(), 0);
  int filled_cells = 0;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      if (!filled[id(r, c)]) continue;
      ++filled_cells;
      if (covered[id(r, c)]) continue;
      int run = 0;
      while (c + run < cols && filled[id(r, c + run)] && !covered[id(r, c + run)]) ++run;
      int rows_covered = 1;
      for (; r + rows_covered < rows; ++rows_covered) {
        bool same = true;
        for (int k = 0; k < run && same; ++k)
          same = filled[id(r + rows_covered, c + k)] && !covered[id(r + rows_covered, c + k)];
        if (!same) break;
      }
      for (int dr = 0; dr < rows_covered; ++dr)
        for (int k = 0; k < run; ++k) covered[id(r + dr, c + k)] = 1;
      RectangleObstacle box;
      box.center = to_mm(Vec2{(c + 0.5 * run) * cell, margin + (r + 0.5 * rows_covered) * cell});
      box.size = to_mm(Vec2{run * cell, rows_covered * cell});
      candidate.obstacles.emplace_back(box);
    }
  candidate.start = {to_mm(0.5 * width), to_mm(0.5 * margin), std::numbers::pi / 2};
  candidate.target = {to_mm(0.5 * width), to_mm(height - 0.5 * margin)};
  const double filled_share = static_cast<double>(filled_cells) / static_cast<double>(filled.size());
  candidate.description = "BARN-style field of " + std::to_string(rows) + " x " + std::to_string(cols) +
                          " cells of " + format_setting(cell) + " m, fill " +
                          format_setting(settings["fill"]) + ", " +
                          std::to_string(settings.integer("smooth")) + " smoothing iterations, " +
                          format_setting(std::round(100.0 * filled_share)) + " % filled";
  return candidate;
}

}  // namespace fuzzynav::sim::detail
