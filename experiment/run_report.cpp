// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/run_report.hpp"

#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "report/html_report.hpp"
#include "report/map.hpp"
#include "report/navigation_layers.hpp"
#include "report/plot.hpp"

namespace fuzzynav::experiment {

namespace {

report::Series series(std::string name, std::string colour, const sim::RunResult& result,
                      double sim::TraceRow::*member, report::LineStyle style) {
  report::Series s;
  s.name = std::move(name);
  s.color = std::move(colour);
  s.style = style;
  s.width = 1.4;
  s.points.reserve(result.trace.size());
  for (const sim::TraceRow& row : result.trace) s.points.push_back({row.t, row.*member});
  return s;
}

}  // namespace

std::string metric_text(const sim::MetricField& field) {
  return std::visit(
      [&](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::nullptr_t>)
          return "-";
        else if constexpr (std::is_same_v<T, bool>)
          return v ? "yes" : "no";
        else if constexpr (std::is_same_v<T, long>)
          return std::to_string(v);
        else if constexpr (std::is_same_v<T, std::string>)
          return v;
        else {
          const std::string& n = field.name;
          int decimals = 3;
          if (n == "real_time_factor") decimals = 0;
          if (n == "wall_time_s" || n == "cpu_time_s") decimals = 4;
          if (n == "rms_jerk" || n == "energy_j" || n == "rms_yaw_accel") decimals = 2;
          return report::format_number(v, decimals);
        }
      },
      field.value);
}

std::string run_report_html(const std::string& scenario_path, const PreparedRun& prepared,
                            const sim::RunResult& result) {
  const sim::Scenario& s = prepared.scenario;
  const sim::Metrics& m = result.metrics;
  report::HtmlReport html("fuzzynav run: " + (s.name.empty() ? scenario_path : s.name));
  const std::vector<std::pair<std::string, std::string>> facts{
      {"scenario", scenario_path},
      {"description", s.description},
      {"outcome", std::string(sim::name_of(m.end_reason)) + " at " + report::format_number(m.sim_time_s, 2) +
                      " s, " + std::to_string(m.collisions) + " collisions"},
      {"navigator",
       prepared.loaded.navigator_path.empty() ? "the paper's (built in)" : prepared.loaded.navigator_path},
      {"rulebase", prepared.rulebase().path},
      {"controller", m.controller},
      {"engine", m.engine},
      {"floor mu", report::format_number(s.ground.mu, 2)},
      {"vehicle", s.vehicle.empty() ? "built-in Table A1" : s.vehicle},
      {"physics step", report::format_number(s.timing.physics_step * 1e3, 2) + " ms, " + m.integrator},
      {"navigation period", report::format_number(s.timing.navigation_period * 1e3, 1) + " ms"},
      {"time limit", report::format_number(s.timing.time_limit, 1) + " s"}};
  html.add_facts(facts);

  std::vector<report::MapTrace> traces;
  report::MapTrace path{"reference point", "#1f77b4", {}, 1.6, false};
  for (const sim::TraceRow& row : result.trace) path.points.push_back({row.x, row.y});
  traces.push_back(std::move(path));
  std::vector<report::MapCells> cells;
  report::add_navigation_layers(result, {}, traces, cells);
  std::vector<report::MapMarker> markers;
  for (const sim::CollisionEvent& event : result.collision_events)
    markers.push_back({event.point, "", "#000000"});
  report::MapOptions options;
  options.title =
      std::string(sim::name_of(m.end_reason)) + " at " + report::format_number(m.sim_time_s, 1) + " s";
  options.footprint = sim::footprint_of(prepared.vehicle());
  html.add_heading("Path");
  std::string caption = "The reference point's path; black dots: collisions";
  if (result.map)
    caption += "; purple squares: the cells the navigator's map held occupied at the end (" +
               std::to_string(result.map->occupied.size()) + " of " +
               std::to_string(result.map->known_cells) +
               " known cells), cyan line: its last planned path, pink dots: the sub-goals it steered for";
  html.add_figure(report::map_svg(s, traces, options, markers, cells), caption);

  report::LineChart speed;
  speed.title = "Forward speed";
  speed.x = {"time", "s", std::nullopt};
  speed.y = {"speed", "m/s", std::nullopt};
  speed.series.push_back(
      series("measured", "#1f77b4", result, &sim::TraceRow::speed, report::LineStyle::Solid));
  speed.series.push_back(
      series("command", "#1f77b4", result, &sim::TraceRow::speed_ref, report::LineStyle::Dotted));
  report::LineChart yaw;
  yaw.title = "Yaw rate";
  yaw.x = {"time", "s", std::nullopt};
  yaw.y = {"yaw rate", "rad/s", std::nullopt};
  yaw.series.push_back(
      series("measured", "#d62728", result, &sim::TraceRow::yaw_rate, report::LineStyle::Solid));
  yaw.series.push_back(
      series("command", "#d62728", result, &sim::TraceRow::yaw_rate_ref, report::LineStyle::Dotted));
  html.add_heading("Speed and yaw rate");
  html.add_figure(report::render_svg_grid({speed, yaw}, 1, {900, 300}),
                  "Measured (solid) and commanded by the navigator (dotted)");

  report::MetricColumn column{m.controller, {}};
  for (const sim::MetricField& field : sim::metric_fields(m))
    column.values.push_back({field.name, metric_text(field)});
  html.add_heading("Metrics");
  html.add_table(report::side_by_side(std::vector<report::MetricColumn>{column}),
                 "Definitions: docs/scenario-format.md");
  return html.str();
}

}  // namespace fuzzynav::experiment
