// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/sweep_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "report/html_report.hpp"
#include "report/plot.hpp"
#include "sim/output.hpp"

namespace fuzzynav::experiment {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

std::string csv_cell(const Json& value) {
  std::string text;
  if (value.is_null()) return "";
  if (value.is_string())
    text = value.get<std::string>();
  else if (value.is_number_float())
    text = mu_text(value.get<double>());
  else
    text = value.dump();
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

Json parsed(const RunRecord& r) { return Json::parse(r.line, nullptr, false); }

// The metrics a sweep report charts, with their axis titles and units.
struct ChartedMetric {
  const char* name;
  const char* label;
  const char* unit;
};
constexpr ChartedMetric kMetrics[] = {
    {"success", "success (goal, no collision)", ""},
    {"trip_time_s", "trip time", "s"},
    {"path_length_m", "path length", "m"},
    {"collisions", "collisions", ""},
    {"min_clearance_m", "minimum clearance", "m"},
    {"rms_center_deviation_m", "rms centre-line deviation", "m"},
    {"rms_jerk", "rms jerk", "m/s^3"},
    {"rms_yaw_accel", "rms yaw acceleration", "rad/s^2"},
    {"max_slip_ratio", "max slip ratio", ""},
    {"energy_j", "motor energy", "J"},
    {"mean_speed_mps", "mean speed", "m/s"},
    {"final_distance_to_target_m", "final distance to the target", "m"},
    {"score", "BARN score", ""},
};

double number_of(const Json& record, const std::string& name) {
  const auto it = record.find(name);
  if (it == record.end()) return std::nan("");
  if (it->is_boolean()) return it->get<bool>() ? 1.0 : 0.0;
  if (it->is_number()) return it->get<double>();
  return std::nan("");
}

struct Keyed {
  std::size_t point;
  std::string controller;
  double mu;
  Json record;
};

// The lines of a chart: controller, then mu when several, then the options after the second.
struct SeriesKey {
  std::string controller;
  std::optional<double> mu;
  std::vector<std::size_t> rest;  // value indices of options 3, 4, ...
  friend bool operator<(const SeriesKey& a, const SeriesKey& b) {
    if (a.controller != b.controller) return controller_rank(a.controller) < controller_rank(b.controller);
    if (a.mu != b.mu) return a.mu.value_or(0) > b.mu.value_or(0);
    return a.rest < b.rest;
  }
};

std::string series_name(const SweepPlan& plan, const SeriesKey& key) {
  std::string name = key.controller;
  if (key.mu) name += " mu " + mu_text(*key.mu);
  for (std::size_t k = 0; k < key.rest.size(); ++k)
    name +=
        ", " + plan.options[k + 2].label() + " " + value_text(plan.options[k + 2].list.values[key.rest[k]]);
  return name;
}

const std::vector<std::string>& line_colours() {
  static const std::vector<std::string> colours{"#d62728", "#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd",
                                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return colours;
}

// Kinematic red, dynamic blue (as in compare's report), the friction values told apart by the
// line style; a palette colour per line when further options make more lines.
std::string colour_of(const SeriesKey& key, std::size_t index) {
  if (key.rest.empty() && key.controller == "dynamic / kinematic") return "#333333";
  if (key.rest.empty() && (key.controller == "kinematic" || key.controller == "dynamic"))
    return key.controller == "kinematic" ? "#d62728" : "#1f77b4";
  return line_colours()[index % line_colours().size()];
}

report::LineStyle style_of(const SweepPlan& plan, const SeriesKey& key) {
  if (!key.rest.empty() || !key.mu) return report::LineStyle::Solid;
  const auto it = std::find(plan.mu.begin(), plan.mu.end(), *key.mu);
  const std::size_t i = static_cast<std::size_t>(it - plan.mu.begin());
  return i % 3 == 0   ? report::LineStyle::Solid
         : i % 3 == 1 ? report::LineStyle::Dashed
                      : report::LineStyle::Dotted;
}

// Charts of `value(records)` against the first option, one per value of the second option.
template <typename Value>
std::string metric_figure(const SweepPlan& plan, const std::vector<Keyed>& runs, const std::string& title,
                          const std::string& y_label, const std::string& unit, Value value,
                          const std::vector<report::Marker>& y_markers = {}) {
  const SweepOption& first = plan.options.front();
  const std::size_t panels = plan.options.size() > 1 ? plan.options[1].list.values.size() : 1;
  const bool several_mu = plan.mu.size() > 1;
  std::vector<report::LineChart> lines;
  std::vector<report::BarChart> bars;
  for (std::size_t panel = 0; panel < panels; ++panel) {
    std::map<SeriesKey, std::map<std::size_t, double>> series;  // key -> first option index -> value
    for (const Keyed& k : runs) {
      const SweepPoint& point = plan.points[k.point];
      if (plan.options.size() > 1 && point.value_index[1] != panel) continue;
      SeriesKey key{k.controller, several_mu ? std::optional<double>(k.mu) : std::nullopt,
                    std::vector<std::size_t>(
                        point.value_index.begin() + std::min<std::size_t>(2, point.value_index.size()),
                        point.value_index.end())};
      const double v = value(k);
      if (std::isfinite(v)) series[key][point.value_index[0]] = v;
    }
    const std::string panel_title =
        plan.options.size() > 1
            ? plan.options[1].label() + " = " + value_text(plan.options[1].list.values[panel])
            : std::string();
    if (first.numeric()) {
      report::LineChart chart;
      chart.title = panel_title.empty() ? title : panel_title;
      chart.x = {first.label(), "", std::nullopt};
      chart.x.log = first.list.log;
      chart.y = {y_label, unit, std::nullopt};
      chart.y_markers = y_markers;
      std::size_t index = 0;
      for (const auto& [key, points] : series) {
        report::Series s;
        s.name = series_name(plan, key);
        s.color = colour_of(key, index++);
        s.style = style_of(plan, key);
        s.width = 1.8;
        // Every value of the first option in order; a point without a value (a run that did not
        // reach the goal, for trip times) breaks the line, so no line bridges a gap.
        std::vector<std::size_t> order(first.list.values.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
          return std::get<double>(first.list.values[x]) < std::get<double>(first.list.values[y]);
        });
        for (const std::size_t i : order) {
          const auto found = points.find(i);
          s.points.push_back(
              {std::get<double>(first.list.values[i]), found == points.end() ? std::nan("") : found->second});
        }
        chart.series.push_back(std::move(s));
      }
      lines.push_back(std::move(chart));
    } else {
      report::BarChart chart;
      chart.title = panel_title.empty() ? title : panel_title;
      chart.category_label = first.label();
      for (const SweepValue& v : first.list.values) chart.categories.push_back(value_text(v));
      chart.y = {y_label, unit, std::nullopt};
      std::size_t index = 0;
      for (const auto& [key, points] : series) {
        report::BarSeries s{series_name(plan, key), colour_of(key, index++), {}};
        for (std::size_t i = 0; i < first.list.values.size(); ++i) {
          const auto found = points.find(i);
          s.values.push_back(found == points.end() ? std::nan("") : found->second);
        }
        chart.series.push_back(std::move(s));
      }
      bars.push_back(std::move(chart));
    }
  }
  const int columns = panels > 1 ? 2 : 1;
  const report::Size cell{panels > 1 ? 560.0 : 820.0, 320.0};
  const std::string grid_title = panels > 1 ? title : std::string();
  return first.numeric() ? report::render_svg_grid(lines, columns, cell, grid_title)
                         : report::render_svg_grid(bars, columns, cell, grid_title);
}

std::string file_name(std::string text) {
  for (char& c : text)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return text;
}

}  // namespace

std::string sweep_summary_csv(const SweepPlan& plan, const std::vector<RunRecord>& records) {
  std::string csv;
  std::vector<std::string> rest;  // the record's other fields, in the first record's order
  for (std::size_t o = 0; o < plan.options.size(); ++o)
    csv += (o ? "," : "") + csv_cell(Json(plan.options[o].label()));
  std::vector<std::string> parameters;
  if (!plan.points.empty())
    for (const auto& [pointer, value] : plan.points.front().parameters) parameters.push_back(pointer);
  for (const std::string& p : parameters) csv += "," + csv_cell(Json(p));
  if (!records.empty()) {
    const Json first = parsed(records.front());
    for (const auto& item : first.items())
      if (item.key() != "point" && item.key() != "parameters") rest.push_back(item.key());
  }
  for (const std::string& name : rest) csv += "," + csv_cell(Json(name));
  csv += "\n";
  for (const RunRecord& r : records) {
    const Json j = parsed(r);
    std::string row;
    const Json& point = j.contains("point") ? j["point"] : Json(Json::array());
    for (std::size_t o = 0; o < plan.options.size(); ++o)
      row += (o ? "," : "") + (o < point.size() ? csv_cell(point[o]) : std::string());
    for (const std::string& p : parameters)
      row +=
          "," + (j.contains("parameters") && j["parameters"].contains(p) ? csv_cell(j["parameters"][p]) : "");
    for (const std::string& name : rest) row += "," + (j.contains(name) ? csv_cell(j[name]) : "");
    csv += row + "\n";
  }
  return csv;
}

void write_sweep_outputs(const fs::path& directory, const SweepPlan& plan,
                         const std::vector<RunRecord>& records) {
  std::vector<Keyed> runs;
  for (const RunRecord& r : records) runs.push_back({r.world_index, r.controller, r.mu, parsed(r)});

  report::HtmlReport html("fuzzynav sweep: " + plan.scenario_path);
  std::vector<std::pair<std::string, std::string>> facts{{"scenario", plan.scenario_path}};
  for (const SweepOption& o : plan.options) facts.push_back({o.flag(), o.text});
  std::string controllers;
  for (const std::string& c : plan.controllers) controllers += (controllers.empty() ? "" : ", ") + c;
  facts.push_back({"controllers", controllers});
  std::string mu = "each point's own floor";
  if (!plan.mu.empty()) {
    mu.clear();
    for (double m : plan.mu) mu += (mu.empty() ? "" : ", ") + mu_text(m);
  }
  facts.push_back({"mu", mu});
  std::string rulebases;
  std::set<std::string> seen;
  for (const SweepPoint& p : plan.points)
    if (seen.insert(p.rulebase_path).second) rulebases += (rulebases.empty() ? "" : ", ") + p.rulebase_path;
  facts.push_back({"rulebase", rulebases});
  facts.push_back({"points", std::to_string(plan.points.size())});
  facts.push_back({"runs", std::to_string(records.size()) + " of " + std::to_string(plan.runs.size())});
  html.add_facts(facts);

  std::vector<std::pair<std::string, std::string>> figures;  // file name, svg
  // The dynamic / kinematic trip-time ratio (the paper's headline), where both ran.
  const bool both =
      std::find(plan.controllers.begin(), plan.controllers.end(), "kinematic") != plan.controllers.end() &&
      std::find(plan.controllers.begin(), plan.controllers.end(), "dynamic") != plan.controllers.end();
  if (both) {
    std::map<std::pair<std::size_t, double>, std::pair<double, double>> trips;  // (point, mu) -> (kin, dyn)
    for (const Keyed& k : runs) {
      auto& t = trips.try_emplace({k.point, k.mu}, std::nan(""), std::nan("")).first->second;
      const double trip =
          k.record.value("reached_goal", false) ? number_of(k.record, "trip_time_s") : std::nan("");
      (k.controller == "kinematic" ? t.first : t.second) = trip;
    }
    std::vector<Keyed> ratio;
    for (const auto& [key, t] : trips)
      ratio.push_back({key.first, "dynamic / kinematic", key.second, t.second / t.first});
    const std::string svg = metric_figure(
        plan, ratio, "Trip time, dynamic / kinematic", "trip time ratio D / K", "",
        [](const Keyed& k) { return k.record.get<double>(); },
        {{1.0, "equal trip times", "#777777"}, {39.0 / 46.0, "paper, Sec. 5: 39 s / 46 s", "#2ca02c"}});
    html.add_heading("Trip-time ratio, dynamic / kinematic");
    html.add_figure(
        svg,
        "Trip time with dynamic control over trip time with kinematic control at each point (both "
        "robots must reach the goal; the paper's Sec. 5 reports 39 s / 46 s = 0.85 on its labyrinth)");
    figures.push_back({"trip_time_ratio", svg});
  }
  html.add_heading("Metrics against " + plan.options.front().label());
  for (const ChartedMetric& m : kMetrics) {
    const std::string name = m.name;
    const std::string svg = metric_figure(plan, runs, m.label, m.label, m.unit, [&](const Keyed& k) {
      if (name == "trip_time_s" && !k.record.value("reached_goal", false)) return std::nan("");
      return number_of(k.record, name);
    });
    html.add_figure(svg, std::string(m.label) + " (" + name + ")" +
                             (name == "trip_time_s" ? ": runs that reached the goal" : ""));
    figures.push_back({name, svg});
  }

  // Every run as a table row.
  report::Table table;
  for (const SweepOption& o : plan.options) table.header.push_back(o.label());
  for (const char* h :
       {"controller", "mu", "end", "trip [s]", "path [m]", "collisions", "max slip", "energy [J]"})
    table.header.push_back(h);
  table.numeric.assign(table.header.size(), true);
  for (const Keyed& k : runs) {
    std::vector<std::string> row;
    for (const SweepValue& v : plan.points[k.point].values) row.push_back(value_text(v));
    row.push_back(k.controller);
    row.push_back(mu_text(k.mu));
    row.push_back(k.record.value("end_reason", ""));
    row.push_back(report::format_number(number_of(k.record, "trip_time_s"), 2));
    row.push_back(report::format_number(number_of(k.record, "path_length_m"), 2));
    row.push_back(report::format_number(number_of(k.record, "collisions"), 0));
    row.push_back(report::format_number(number_of(k.record, "max_slip_ratio"), 3));
    row.push_back(report::format_number(number_of(k.record, "energy_j"), 1));
    table.rows.push_back(std::move(row));
  }
  html.add_heading("Runs");
  html.add_table(table,
                 "Every run in grid order (runs.jsonl has every metric; summary.csv the same as a table)");

  sim::write_file_atomic(directory / "summary.csv", sweep_summary_csv(plan, records));
  sim::ensure_directory(directory / "figures");
  for (const auto& [name, svg] : figures)
    sim::write_file_atomic(directory / "figures" / (file_name(name) + ".svg"), svg);
  sim::write_file_atomic(directory / "report.html", html.str());
}

}  // namespace fuzzynav::experiment
