// SPDX-License-Identifier: GPL-3.0-or-later
// A top-down map of a scenario's world with traces (paper Fig. 7 and 9): walls, obstacles,
// ground zones, the start pose, the target and its goal disc, and any number of traces (e.g.
// the left and right wheel traces of each controller), as one SVG document.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/geometry.hpp"
#include "sim/scenario.hpp"

namespace fuzzynav::report {

struct MapTrace {
  std::string label;               // legend text; empty: not in the legend
  std::string colour = "#1f77b4";  // any CSS colour
  std::vector<sim::Vec2> points;   // world coordinates, m
  double width_px = 1.5;
  bool dashed = false;
  bool dotted = false;  // dots (e.g. a trail of sub-goals); overrides `dashed`
};

// Square cells of a grid drawn filled (e.g. the occupied cells of a navigator's online map,
// nav::MapSnapshot), under the traces; one legend entry (a square) when labelled.
struct MapCells {
  std::string label;
  std::string colour = "#9467bd";
  double opacity = 0.55;
  double size_m = 0.1;             // the cells' side
  std::vector<sim::Vec2> centres;  // world coordinates, m
};

// A labelled point, e.g. where a collision happened.
struct MapMarker {
  sim::Vec2 position;
  std::string label;
  std::string colour = "#d62728";
};

struct MapOptions {
  std::string title;
  double max_width_px = 960.0;  // the map is scaled to fit this box, keeping its aspect ratio
  double max_height_px = 720.0;
  double margin_m = 0.5;  // world margin around the walls
  bool show_zones = true;
  bool show_grid = true;  // a 1 m grid (5 m on large worlds)
  bool show_start_footprint = true;
  sim::Footprint footprint;  // drawn at the start pose
};

// The SVG document (a complete <svg> element, no external references).
// `cells` are drawn over the walls and obstacles (semi-transparent, so that a map's cells and the
// true walls both show) and under the traces; without cells the document is what it always was.
std::string map_svg(const sim::Scenario& scenario, std::span<const MapTrace> traces = {},
                    const MapOptions& options = {}, std::span<const MapMarker> markers = {},
                    std::span<const MapCells> cells = {});

// The wheel-ground contact points along a run: the powered wheels sit at +-track/2 on the body
// y-axis, `axle_offset` ahead of the reference point (l_x of Table A1).
struct WheelTraces {
  std::vector<sim::Vec2> left;
  std::vector<sim::Vec2> right;
};
WheelTraces wheel_traces(std::span<const sim::Pose2> poses, double track, double axle_offset = 0.0);

}  // namespace fuzzynav::report
