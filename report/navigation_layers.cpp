// SPDX-License-Identifier: GPL-3.0-or-later
#include "report/navigation_layers.hpp"

namespace fuzzynav::report {

MapCells occupied_cells(const nav::MapSnapshot& map, const NavigationLayerStyle& style) {
  MapCells cells;
  cells.label = style.labelled ? "map: occupied cells" : "";
  cells.colour = style.cell_colour;
  cells.size_m = map.resolution;
  cells.centres.reserve(map.occupied.size());
  for (const std::int32_t cell : map.occupied) {
    const nav::Point c = map.centre(cell);
    cells.centres.push_back({c.x, c.y});
  }
  return cells;
}

std::vector<sim::Vec2> subgoal_trail(std::span<const sim::TraceRow> rows) {
  std::vector<sim::Vec2> trail;
  for (const sim::TraceRow& row : rows)
    if (trail.empty() || trail.back().x != row.goal_x || trail.back().y != row.goal_y)
      trail.push_back({row.goal_x, row.goal_y});
  return trail;
}

void add_navigation_layers(const sim::RunResult& result, const NavigationLayerStyle& style,
                           std::vector<MapTrace>& traces, std::vector<MapCells>& cells) {
  if (!result.map) return;
  cells.push_back(occupied_cells(*result.map, style));
  MapTrace path{style.labelled ? "last planned path" : "",
                style.path_colour,
                {},
                style.dashed_path ? 1.1 : 1.8,
                style.dashed_path};
  for (const nav::Point& p : result.map->path) path.points.push_back({p.x, p.y});
  if (path.points.size() >= 2) traces.push_back(std::move(path));  // none: no path at the end
  MapTrace trail{style.labelled ? "sub-goals" : "", style.trail_colour, subgoal_trail(result.trace), 2.0};
  trail.dotted = true;
  traces.push_back(std::move(trail));
}

}  // namespace fuzzynav::report
