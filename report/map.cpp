// SPDX-License-Identifier: GPL-3.0-or-later
#include "report/map.hpp"

#include <algorithm>
#include <cmath>

#include "report/detail/number.hpp"
#include "report/svg.hpp"

namespace fuzzynav::report {
namespace {

// Map coordinates and labels: `decimals` places, a non-finite value as 0 (a negative zero keeps
// its sign, "-0.00", as it always has: valid SVG, and the maps stay byte-identical).
std::string fixed(double value, int decimals = 2) {
  return detail::fixed_text(std::isfinite(value) ? value : 0.0, decimals);
}

// World metres -> SVG pixels (y flipped: north is up).
struct Frame {
  double min_x = 0.0;
  double max_y = 0.0;
  double scale = 1.0;  // px per m
  double top = 0.0;    // px above the map (title)

  double x(double wx) const { return (wx - min_x) * scale; }
  double y(double wy) const { return top + (max_y - wy) * scale; }
  std::string point(sim::Vec2 p) const { return fixed(x(p.x)) + "," + fixed(y(p.y)); }
};

std::string points_list(const Frame& frame, std::span<const sim::Vec2> points) {
  std::string out;
  out.reserve(points.size() * 14);
  for (const sim::Vec2& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    if (!out.empty()) out += ' ';
    out += frame.point(p);
  }
  return out;
}

std::string zone_fill(const sim::Ground& ground, const sim::Ground& base) {
  if (ground.slope > 0.0 && ground.mu < base.mu) return "#e4d7f5";
  if (ground.slope > 0.0) return "#fde7c4";
  if (ground.mu < base.mu) return "#d4e6fb";
  return "#e9f5e1";
}

// The zone's ground in words: "mu 0.45" or "mu 0.75, slope 3.4 deg".
std::string zone_label(const sim::Ground& ground) {
  std::string label = "mu " + fixed(ground.mu, 2);
  if (ground.slope > 0.0) label += ", slope " + fixed(ground.slope * 180.0 / std::numbers::pi, 1) + " deg";
  return label;
}

// A trace's stroke pattern (nothing for a solid line: the maps stay byte-identical).
std::string dash_attribute(const MapTrace& trace) {
  if (trace.dotted) return " stroke-dasharray=\"1.5 3\" stroke-linecap=\"round\"";
  return trace.dashed ? " stroke-dasharray=\"6 3\"" : "";
}

void include(sim::Bounds& box, sim::Vec2 p, bool& first) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
  if (first) {
    box = {p, p};
    first = false;
    return;
  }
  box.min = {std::min(box.min.x, p.x), std::min(box.min.y, p.y)};
  box.max = {std::max(box.max.x, p.x), std::max(box.max.y, p.y)};
}

}  // namespace

WheelTraces wheel_traces(std::span<const sim::Pose2> poses, double track, double axle_offset) {
  WheelTraces traces;
  traces.left.reserve(poses.size());
  traces.right.reserve(poses.size());
  for (const sim::Pose2& pose : poses) {
    traces.left.push_back(sim::to_world(pose, {axle_offset, 0.5 * track}));
    traces.right.push_back(sim::to_world(pose, {axle_offset, -0.5 * track}));
  }
  return traces;
}

std::string map_svg(const sim::Scenario& scenario, std::span<const MapTrace> traces,
                    const MapOptions& options, std::span<const MapMarker> markers,
                    std::span<const MapCells> cells) {
  // The extent: walls, obstacles, zones, start, target (and traces that leave the walls).
  sim::Bounds box{};
  bool first = true;
  for (const sim::Wall& wall : scenario.walls)
    for (sim::Vec2 p : wall.points) include(box, p, first);
  for (const sim::Obstacle& obstacle : scenario.obstacles) {
    if (const auto* c = std::get_if<sim::CircleObstacle>(&obstacle)) {
      include(box, c->center - sim::Vec2{c->radius, c->radius}, first);
      include(box, c->center + sim::Vec2{c->radius, c->radius}, first);
    } else if (const auto* r = std::get_if<sim::RectangleObstacle>(&obstacle)) {
      const double reach = 0.5 * std::hypot(r->size.x, r->size.y);
      include(box, r->center - sim::Vec2{reach, reach}, first);
      include(box, r->center + sim::Vec2{reach, reach}, first);
    } else if (const auto* p = std::get_if<sim::PolygonObstacle>(&obstacle)) {
      for (sim::Vec2 q : p->points) include(box, q, first);
    }
  }
  if (options.show_zones)
    for (const sim::GroundZone& zone : scenario.zones)
      for (sim::Vec2 p : zone.polygon) include(box, p, first);
  include(box, scenario.start.pose().position(), first);
  include(box, scenario.target, first);
  for (const MapTrace& trace : traces)
    for (sim::Vec2 p : trace.points) include(box, p, first);
  box.min = box.min - sim::Vec2{options.margin_m, options.margin_m};
  box.max = box.max + sim::Vec2{options.margin_m, options.margin_m};
  const double world_width = std::max(box.max.x - box.min.x, 1.0);
  const double world_height = std::max(box.max.y - box.min.y, 1.0);

  std::size_t legend_entries = 0;
  for (const MapTrace& trace : traces) legend_entries += trace.label.empty() ? 0 : 1;
  for (const MapCells& layer : cells) legend_entries += layer.label.empty() ? 0 : 1;
  const double title_px = options.title.empty() ? 0.0 : 26.0;
  const double legend_row_px = 18.0;
  const double legend_px = legend_entries > 0 ? 10.0 + legend_row_px * double((legend_entries + 2) / 3) : 0.0;
  const double scale_bar_px = 28.0;
  Frame frame;
  frame.scale =
      std::min(options.max_width_px / world_width,
               std::max(10.0, options.max_height_px - title_px - legend_px - scale_bar_px) / world_height);
  frame.min_x = box.min.x;
  frame.max_y = box.max.y;
  frame.top = title_px;
  const double width = world_width * frame.scale;
  const double map_bottom = title_px + world_height * frame.scale;
  const double height = map_bottom + scale_bar_px + legend_px;

  SvgDocument svg(width, height);
  svg.rect(0, 0, width, height, "#ffffff");
  if (!options.title.empty()) svg.text(8, 18, options.title, 15);
  svg.rect(0, title_px, width, world_height * frame.scale, "#fbfbf8", "#cccccc");

  if (options.show_grid) {
    const double step = world_width > 40.0 || world_height > 40.0 ? 5.0 : 1.0;
    std::string grid;
    for (double gx = std::ceil(box.min.x / step) * step; gx <= box.max.x; gx += step)
      grid += "M" + fixed(frame.x(gx)) + " " + fixed(title_px) + "V" + fixed(map_bottom);
    for (double gy = std::ceil(box.min.y / step) * step; gy <= box.max.y; gy += step)
      grid += "M0 " + fixed(frame.y(gy)) + "H" + fixed(width);
    svg.raw("<path class=\"grid\" d=\"" + grid +
            "\" stroke=\"#ececec\" stroke-width=\"0.7\" fill=\"none\"/>");
  }

  if (options.show_zones) {
    for (const sim::GroundZone& zone : scenario.zones) {
      const sim::Ground ground = zone.ground(scenario.ground);
      svg.raw("<polygon class=\"zone\" points=\"" + points_list(frame, zone.polygon) + "\" fill=\"" +
              zone_fill(ground, scenario.ground) + "\" stroke=\"#9db4cf\" stroke-dasharray=\"4 3\"/>");
      sim::Vec2 centre{};
      for (sim::Vec2 p : zone.polygon) centre = centre + p;
      centre = (1.0 / double(zone.polygon.size())) * centre;
      // Name and ground on two lines, so that labels of narrow neighbouring zones overlap less.
      if (!zone.name.empty()) svg.text(frame.x(centre.x), frame.y(centre.y) - 6, zone.name, 10, "middle");
      svg.text(frame.x(centre.x), frame.y(centre.y) + (zone.name.empty() ? 0 : 6), zone_label(ground), 10,
               "middle");
    }
  }

  for (const sim::Obstacle& obstacle : scenario.obstacles) {
    if (const auto* c = std::get_if<sim::CircleObstacle>(&obstacle)) {
      svg.raw("<circle class=\"obstacle\" cx=\"" + fixed(frame.x(c->center.x)) + "\" cy=\"" +
              fixed(frame.y(c->center.y)) + "\" r=\"" + fixed(c->radius * frame.scale) +
              "\" fill=\"#8c8c8c\" stroke=\"#444444\"/>");
    } else {
      std::vector<sim::Vec2> outline;
      if (const auto* r = std::get_if<sim::RectangleObstacle>(&obstacle)) {
        const double hx = 0.5 * r->size.x, hy = 0.5 * r->size.y;
        for (sim::Vec2 corner :
             {sim::Vec2{hx, -hy}, sim::Vec2{hx, hy}, sim::Vec2{-hx, hy}, sim::Vec2{-hx, -hy}})
          outline.push_back(r->center + sim::rotate(corner, r->angle));
      } else if (const auto* p = std::get_if<sim::PolygonObstacle>(&obstacle)) {
        outline = p->points;
      }
      svg.raw("<polygon class=\"obstacle\" points=\"" + points_list(frame, outline) +
              "\" fill=\"#8c8c8c\" stroke=\"#444444\"/>");
    }
  }

  for (const sim::Wall& wall : scenario.walls) {
    const std::string element = wall.closed ? "polygon" : "polyline";
    svg.raw("<" + element + " class=\"wall\" points=\"" + points_list(frame, wall.points) +
            "\" fill=\"none\" stroke=\"#222222\" stroke-width=\"3\" stroke-linejoin=\"round\"/>");
  }

  // The goal disc and the target.
  const double tx = frame.x(scenario.target.x), ty = frame.y(scenario.target.y);
  svg.raw("<circle class=\"goal\" cx=\"" + fixed(tx) + "\" cy=\"" + fixed(ty) + "\" r=\"" +
          fixed(std::max(scenario.goal_radius * frame.scale, 3.0)) +
          "\" fill=\"#2ca02c\" fill-opacity=\"0.2\" stroke=\"#2ca02c\"/>");
  svg.line(tx - 5, ty, tx + 5, ty, "#2ca02c", 1.5);
  svg.line(tx, ty - 5, tx, ty + 5, "#2ca02c", 1.5);
  // The label to the left of the target when it would run off the map's right edge.
  if (tx + 50.0 > width)
    svg.text(tx - 7, ty - 7, "target", 11, "end");
  else
    svg.text(tx + 7, ty - 7, "target", 11);

  // The start pose: the footprint and an arrow along the heading.
  const sim::Pose2 start = scenario.start.pose();
  if (options.show_start_footprint) {
    const sim::Footprint& f = options.footprint;
    std::vector<sim::Vec2> outline;
    for (sim::Vec2 corner : {sim::Vec2{f.front, -f.half_width}, sim::Vec2{f.front, f.half_width},
                             sim::Vec2{-f.rear, f.half_width}, sim::Vec2{-f.rear, -f.half_width}})
      outline.push_back(sim::to_world(start, corner));
    svg.raw("<polygon class=\"robot\" points=\"" + points_list(frame, outline) +
            "\" fill=\"#ff7f0e\" fill-opacity=\"0.25\" stroke=\"#ff7f0e\"/>");
  }
  const sim::Vec2 tip = sim::to_world(start, {0.6, 0.0});
  svg.line(frame.x(start.x), frame.y(start.y), frame.x(tip.x), frame.y(tip.y), "#ff7f0e", 2);
  svg.text(frame.x(start.x), frame.y(start.y) + 16, "start", 11, "middle");

  // Cells: one path of squares per layer (a few thousand cells stay a few tens of kB).
  for (const MapCells& layer : cells) {
    if (layer.centres.empty()) continue;
    const double side = std::max(layer.size_m * frame.scale, 0.5);
    const std::string h = fixed(side), v = fixed(side), back = fixed(-side);
    std::string d;
    d.reserve(layer.centres.size() * 32);
    for (const sim::Vec2& c : layer.centres) {
      if (!std::isfinite(c.x) || !std::isfinite(c.y)) continue;
      d += "M" + fixed(frame.x(c.x) - 0.5 * side) + " " + fixed(frame.y(c.y) - 0.5 * side) + "h" + h + "v" +
           v + "h" + back + "z";
    }
    svg.raw("<path class=\"map-cells\" d=\"" + d + "\" fill=\"" + xml_escape(layer.colour) +
            "\" fill-opacity=\"" + fixed(layer.opacity) + "\" stroke=\"none\"/>");
  }

  for (const MapTrace& trace : traces) {
    if (trace.points.size() < 2) continue;
    svg.raw("<polyline class=\"trace\" fill=\"none\" stroke=\"" + xml_escape(trace.colour) +
            "\" stroke-width=\"" + fixed(trace.width_px) + "\"" + dash_attribute(trace) +
            " stroke-linejoin=\"round\" points=\"" + points_list(frame, trace.points) + "\"/>");
  }

  for (const MapMarker& marker : markers) {
    const double mx = frame.x(marker.position.x), my = frame.y(marker.position.y);
    svg.raw("<circle class=\"marker\" cx=\"" + fixed(mx) + "\" cy=\"" + fixed(my) + "\" r=\"4\" fill=\"" +
            xml_escape(marker.colour) + "\"/>");
    if (!marker.label.empty()) svg.text(mx + 6, my - 4, marker.label, 10);
  }

  // Scale bar: the largest of 1, 2, 5, 10 m that fits a quarter of the width.
  double bar = 1.0;
  for (double candidate : {2.0, 5.0, 10.0, 20.0, 50.0})
    if (candidate * frame.scale <= 0.25 * width) bar = candidate;
  const double bar_y = map_bottom + 16;
  svg.line(10, bar_y, 10 + bar * frame.scale, bar_y, "#222222", 2);
  svg.line(10, bar_y - 4, 10, bar_y + 4, "#222222", 1);
  svg.line(10 + bar * frame.scale, bar_y - 4, 10 + bar * frame.scale, bar_y + 4, "#222222", 1);
  svg.text(16 + bar * frame.scale, bar_y + 4, fixed(bar, 0) + " m", 11);

  // Legend: three entries per row under the scale bar.
  std::size_t entry = 0;
  for (const MapTrace& trace : traces) {
    if (trace.label.empty()) continue;
    const double column_width = width / 3.0;
    const double lx = 10 + column_width * double(entry % 3);
    const double ly = map_bottom + scale_bar_px + 10 + legend_row_px * double(entry / 3);
    svg.raw("<line x1=\"" + fixed(lx) + "\" y1=\"" + fixed(ly) + "\" x2=\"" + fixed(lx + 24) + "\" y2=\"" +
            fixed(ly) + "\" stroke=\"" + xml_escape(trace.colour) + "\" stroke-width=\"" +
            fixed(std::max(trace.width_px, 2.0)) + "\"" + dash_attribute(trace) + "/>");
    svg.text(lx + 30, ly + 4, trace.label, 11);
    ++entry;
  }
  for (const MapCells& layer : cells) {
    if (layer.label.empty()) continue;
    const double column_width = width / 3.0;
    const double lx = 10 + column_width * double(entry % 3);
    const double ly = map_bottom + scale_bar_px + 10 + legend_row_px * double(entry / 3);
    svg.rect(lx + 7, ly - 5, 10, 10, layer.colour);
    svg.text(lx + 30, ly + 4, layer.label, 11);
    ++entry;
  }
  return svg.str();
}

}  // namespace fuzzynav::report
