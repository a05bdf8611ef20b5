// SPDX-License-Identifier: GPL-3.0-or-later
// What a navigator with layers knew and planned, drawn on a run's map (issue 14, item 5): the
// occupied cells of its online map and its last planned path at the end of the run
// (sim::RunResult::map, nav::MapSnapshot) and the trail of the sub-goals the rulebase steered
// for (the trace's goal_x, goal_y). Used by `fuzzynav run`'s and `compare`'s report.html and by
// the worst-world maps of a bench's report.html (docs/navigation.md, "What the reports draw").
#pragma once

#include <span>
#include <string>
#include <vector>

#include "report/map.hpp"
#include "sim/run.hpp"

namespace fuzzynav::report {

struct NavigationLayerStyle {
  std::string cell_colour = "#9467bd";
  std::string path_colour = "#17becf";
  std::string trail_colour = "#e377c2";
  bool dashed_path = false;  // for maps with several runs' traces (bench): dashed, thinner
  bool labelled = true;      // legend entries ("map: occupied cells", "last planned path", "sub-goals")
};

// The occupied cells of the snapshot, as squares of its resolution.
MapCells occupied_cells(const nav::MapSnapshot& map, const NavigationLayerStyle& style = {});
// The sub-goals of the trace rows in order, consecutive repeats dropped.
std::vector<sim::Vec2> subgoal_trail(std::span<const sim::TraceRow> rows);

// Appends the run's layers (nothing for a run without a map snapshot: the paper's navigator, or
// a run made without its trace): the cells to `cells`, the last path and the sub-goal trail to
// `traces`.
void add_navigation_layers(const sim::RunResult& result, const NavigationLayerStyle& style,
                           std::vector<MapTrace>& traces, std::vector<MapCells>& cells);

}  // namespace fuzzynav::report
