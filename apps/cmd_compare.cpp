// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav compare: the paper's first experiment (Sec. 5, Fig. 7-10): the same scenario with the
// kinematic and the dynamic controller, side by side. Writes DIR/comparison.json,
// DIR/report.html and each run's files under DIR/kinematic/ and DIR/dynamic/.
#include <CLI/App.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "apps/cmd_run.hpp"
#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "report/html_report.hpp"
#include "report/map.hpp"
#include "report/plot.hpp"
#include "sim/output.hpp"
#include "sim/run_output.hpp"

namespace fuzzynav::app {
namespace {

struct CompareOptions {
  std::string scenario;
  RunOverrides overrides;
  std::string out;
  bool json = false;
};

struct ControllerRun {
  std::string name;
  sim::Scenario scenario;
  sim::RunResult result;
};

// Table cells: numbers with a precision that suits the metric.
std::string cell(const sim::MetricField& field) {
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

report::Table metrics_table(const std::vector<ControllerRun>& runs) {
  std::vector<report::MetricColumn> columns;
  for (const ControllerRun& run : runs) {
    report::MetricColumn column{run.name, {}};
    for (const sim::MetricField& field : sim::metric_fields(run.result.metrics)) {
      if (field.name == "controller" || field.name == "center_deviation_samples") continue;
      column.values.push_back({field.name, cell(field)});
    }
    columns.push_back(std::move(column));
  }
  return report::side_by_side(columns);
}

const char* kKinematicColour = "#d62728";
const char* kDynamicColour = "#1f77b4";

std::string colour_of(const std::string& name) {
  return name == "kinematic" ? kKinematicColour : kDynamicColour;
}

std::vector<sim::Pose2> poses_of(const sim::RunResult& result) {
  std::vector<sim::Pose2> poses;
  poses.reserve(result.trace.size());
  for (const sim::TraceRow& row : result.trace) poses.push_back({row.x, row.y, row.yaw});
  return poses;
}

// Fig. 7 / 9: the world with one controller's left and right wheel traces.
std::string wheel_trace_map(const PreparedRun& prepared, const ControllerRun& run) {
  const report::WheelTraces wheels =
      report::wheel_traces(poses_of(run.result), prepared.vehicle().track, prepared.vehicle().axle_offset);
  const std::string colour = colour_of(run.name);
  std::vector<report::MapTrace> traces{{"left wheel", colour, wheels.left, 1.3, false},
                                       {"right wheel", colour, wheels.right, 1.3, true}};
  std::vector<report::MapMarker> markers;
  for (const sim::CollisionEvent& event : run.result.collision_events)
    markers.push_back({event.point, "", "#000000"});
  report::MapOptions options;
  options.title = run.name + " control: " + std::string(sim::name_of(run.result.metrics.end_reason)) +
                  " at " + report::format_number(run.result.metrics.sim_time_s, 1) + " s";
  options.max_width_px = 620;
  options.max_height_px = 520;
  options.footprint = sim::footprint_of(prepared.vehicle());
  return report::map_svg(run.scenario, traces, options, markers);
}

report::Series series(const std::string& name, const std::string& colour, const sim::RunResult& result,
                      double sim::TraceRow::*member, report::LineStyle style = report::LineStyle::Solid) {
  report::Series s;
  s.name = name;
  s.color = colour;
  s.style = style;
  s.width = 1.4;
  s.points.reserve(result.trace.size());
  for (const sim::TraceRow& row : result.trace) s.points.push_back({row.t, row.*member});
  return s;
}

// Fig. 8: speed and yaw rate over time, measured and commanded, both controllers.
std::string speed_and_yaw_rate_chart(const std::vector<ControllerRun>& runs) {
  report::LineChart speed;
  speed.title = "Forward speed";
  speed.x = {"time", "s", std::nullopt};
  speed.y = {"speed", "m/s", std::nullopt};
  report::LineChart yaw;
  yaw.title = "Yaw rate";
  yaw.x = {"time", "s", std::nullopt};
  yaw.y = {"yaw rate", "rad/s", std::nullopt};
  for (const ControllerRun& run : runs) {
    const std::string colour = colour_of(run.name);
    speed.series.push_back(series(run.name, colour, run.result, &sim::TraceRow::speed));
    speed.series.push_back(series(run.name + " command", colour, run.result, &sim::TraceRow::speed_ref,
                                  report::LineStyle::Dotted));
    yaw.series.push_back(series(run.name, colour, run.result, &sim::TraceRow::yaw_rate));
    yaw.series.push_back(series(run.name + " command", colour, run.result, &sim::TraceRow::yaw_rate_ref,
                                report::LineStyle::Dotted));
  }
  return report::render_svg_grid({speed, yaw}, 1, {900, 300}, "Speed and yaw rate (paper Fig. 8)");
}

// Fig. 10: the wheels' angular speeds.
std::string wheel_speed_chart(const std::vector<ControllerRun>& runs) {
  std::vector<report::LineChart> charts;
  for (const ControllerRun& run : runs) {
    report::LineChart chart;
    chart.title = run.name + " control";
    chart.x = {"time", "s", std::nullopt};
    chart.y = {"wheel speed", "rad/s", std::nullopt};
    chart.series.push_back(series("right wheel", "#1f77b4", run.result, &sim::TraceRow::omega_right));
    chart.series.push_back(
        series("left wheel", "#ff7f0e", run.result, &sim::TraceRow::omega_left, report::LineStyle::Dashed));
    charts.push_back(std::move(chart));
  }
  return report::render_svg_grid(charts, 1, {900, 260}, "Wheel angular speeds (paper Fig. 10)");
}

std::string slip_chart(const std::vector<ControllerRun>& runs) {
  report::LineChart chart;
  chart.title = "Slip ratio of the right and left wheels";
  chart.x = {"time", "s", std::nullopt};
  chart.y = {"slip ratio", "", std::nullopt};
  for (const ControllerRun& run : runs) {
    const std::string colour = colour_of(run.name);
    chart.series.push_back(series(run.name + " right", colour, run.result, &sim::TraceRow::slip_right));
    chart.series.push_back(
        series(run.name + " left", colour, run.result, &sim::TraceRow::slip_left, report::LineStyle::Dashed));
  }
  return report::render_svg(chart, {900, 300});
}

std::string report_html(const CompareOptions& o, const PreparedRun& prepared,
                        const std::vector<ControllerRun>& runs, const report::Table& table) {
  const sim::Scenario& s = prepared.scenario;
  report::HtmlReport html("fuzzynav compare: " + (s.name.empty() ? o.scenario : s.name));
  std::vector<std::pair<std::string, std::string>> facts{
      {"scenario", o.scenario},
      {"description", s.description},
      {"rulebase", prepared.rulebase().path},
      {"navigator",
       prepared.loaded.navigator_path.empty() ? "the paper's (built in)" : prepared.loaded.navigator_path},
      {"engine", std::string(sim::name_of(s.engine))},
      {"floor mu", report::format_number(s.ground.mu, 2) + (o.overrides.mu ? " (--mu)" : "")},
      {"vehicle", s.vehicle.empty() ? "built-in Table A1" : s.vehicle},
      {"physics step", report::format_number(s.timing.physics_step * 1e3, 2) + " ms, " +
                           runs.front().result.metrics.integrator},
      {"navigation period", report::format_number(s.timing.navigation_period * 1e3, 1) + " ms"},
      {"time limit", report::format_number(s.timing.time_limit, 1) + " s"}};
  html.add_facts(facts);
  html.add_heading("Metrics");
  html.add_table(table,
                 "Kinematic and dynamic control on the same scenario (definitions: docs/scenario-format.md)");
  html.add_heading("Wheel traces (paper Fig. 7 and 9)");
  std::vector<std::pair<std::string, std::string>> maps;
  for (const ControllerRun& run : runs)
    maps.push_back({wheel_trace_map(prepared, run),
                    run.name + " control: left wheel solid, right wheel dashed; black dots: collisions"});
  html.add_figure_row(maps);
  html.add_heading("Speed and yaw rate (paper Fig. 8)");
  html.add_figure(speed_and_yaw_rate_chart(runs), "Measured (solid) and commanded by the navigator (dotted)");
  html.add_heading("Wheel angular speeds (paper Fig. 10)");
  html.add_figure(wheel_speed_chart(runs), "Right (solid) and left (dashed) wheel");
  html.add_heading("Slip");
  html.add_figure(slip_chart(runs), "Longitudinal slip ratio, right (solid) and left (dashed)");
  return html.str();
}

int run_compare(const CompareOptions& o) {
  const std::optional<PreparedRun> prepared = app::prepare_run(o.scenario, o.overrides, std::cerr);
  if (!prepared) return kFailure;

  std::vector<ControllerRun> runs;
  for (const auto& [name, kind] : {std::pair{"kinematic", sim::ControllerKind::Kinematic},
                                   std::pair{"dynamic", sim::ControllerKind::Dynamic}}) {
    ControllerRun run{name, prepared->scenario, {}};
    run.scenario.controller = kind;
    runs.push_back(std::move(run));
  }
  sim::RunOptions options;
  options.regions = prepared->regions;
  // Two independent runs over the same const world, vehicle and evaluator prototype.
  std::vector<std::exception_ptr> errors(runs.size());
  {
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < runs.size(); ++i)
      threads.emplace_back([&, i] {
        try {
          runs[i].result = sim::run(prepared->setup(&runs[i].scenario), options);
        } catch (...) {
          errors[i] = std::current_exception();
        }
      });
    for (std::thread& t : threads) t.join();
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);

  const std::filesystem::path out(o.out);
  sim::ensure_directory(out);
  for (const ControllerRun& run : runs)
    sim::write_run_outputs(out / run.name, run.scenario, run.result, &prepared->loaded.navigation->spec);
  const std::vector<std::pair<std::string, const sim::Metrics*>> metrics{
      {"kinematic", &runs[0].result.metrics}, {"dynamic", &runs[1].result.metrics}};
  const std::string comparison = sim::comparison_json(metrics);
  const report::Table table = metrics_table(runs);
  const std::string html = report_html(o, *prepared, runs, table);
  sim::write_file_atomic(out / "comparison.json", comparison);
  sim::write_file_atomic(out / "report.html", html);

  if (o.json) {
    std::cout << comparison;
    return kSuccess;
  }
  std::printf("compare: %s (mu %s), kinematic vs dynamic control\n", o.scenario.c_str(),
              report::format_number(prepared->scenario.ground.mu, 2).c_str());
  std::cout << report::format_text_table(table);
  // The paper's figures for this scenario, where its metadata states them ("paper_result").
  if (const auto metadata = nlohmann::json::parse(prepared->scenario.metadata, nullptr, false);
      metadata.is_object() && metadata.contains("paper_result") && metadata["paper_result"].is_string())
    std::printf("%s\n", metadata["paper_result"].get<std::string>().c_str());
  std::printf("report: %s\n", (out / "report.html").string().c_str());
  std::printf("comparison: %s\n", (out / "comparison.json").string().c_str());
  return kSuccess;
}

const CommandRegistration registration{Command{
    "compare",
    "Run a scenario with the kinematic and the dynamic controller; side-by-side metrics and a report", 51,
    [](CLI::App& sub) -> Runner {
      auto o = std::make_shared<CompareOptions>();
      sub.add_option("scenario", o->scenario, "Scenario file (JSON, docs/scenario-format.md)")->required();
      sub.add_option("--mu", o->overrides.mu,
                     "Floor friction in " + mu_range_text() +
                         ": the floor gets M and every zone's mu is scaled by M / the floor's mu");
      sub.add_option("--rulebase", o->overrides.rulebase,
                     "Rulebase file (default: the navigator's given by --navigator, else the scenario's)");
      sub.add_option("--navigator", o->overrides.navigator,
                     "Navigator file (docs/navigation.md; default: the scenario's, else the paper's)");
      sub.add_option("--vehicle", o->overrides.vehicle,
                     "Vehicle file (default: the scenario's, else Table A1)");
      sub.add_option("--engine", o->overrides.engine,
                     "Fuzzy engine: native or fuzzylite (default: the scenario's)");
      sub.add_option("--integrator", o->overrides.integrator,
                     integrator_help() + " (default: the scenario's)");
      add_output_option(sub, o->out, "Output directory: comparison.json, report.html, kinematic/, dynamic/")
          ->required();
      sub.add_flag("--json", o->json, "Print comparison.json to stdout instead of the table");
      return [o] { return run_compare(*o); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
