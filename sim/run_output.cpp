// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/run_output.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>

#include "sim/output.hpp"

namespace fuzzynav::sim {
namespace {

MetricField number(std::string name, double value) {
  if (!std::isfinite(value)) return {std::move(name), nullptr};
  return {std::move(name), value};
}

}  // namespace

std::vector<MetricField> metric_fields(const Metrics& m) {
  std::vector<MetricField> f;
  f.push_back({"reached_goal", m.reached_goal});
  f.push_back({"end_reason", std::string(name_of(m.end_reason))});
  f.push_back(number("trip_time_s", m.trip_time_s));
  f.push_back(number("path_length_m", m.path_length_m));
  f.push_back({"collisions", m.collisions});
  f.push_back(number("min_clearance_m", m.min_clearance_m));
  f.push_back(number("rms_center_deviation_m", m.rms_center_deviation_m));
  f.push_back(number("rms_jerk", m.rms_jerk));
  f.push_back(number("rms_yaw_accel", m.rms_yaw_accel));
  f.push_back(number("max_slip_ratio", m.max_slip_ratio));
  f.push_back(number("energy_j", m.energy_j));
  f.push_back(number("sim_time_s", m.sim_time_s));
  f.push_back(number("wall_time_s", m.wall_time_s));
  f.push_back(number("real_time_factor", m.real_time_factor));
  f.push_back(number("cpu_time_s", m.cpu_time_s));
  for (const RegionDeviation& r : m.regions)
    f.push_back(number("rms_center_deviation_m." + r.name, r.rms_center_deviation_m));
  f.push_back(number("final_distance_to_target_m", m.final_distance_to_target_m));
  f.push_back(number("mean_speed_mps", m.mean_speed_mps));
  f.push_back(number("max_speed_mps", m.max_speed_mps));
  f.push_back(number("max_penetration_m", m.max_penetration_m));
  f.push_back({"center_deviation_samples", m.center_deviation_samples});
  f.push_back({"controller_faults", m.controller_faults});
  f.push_back({"navigator_undefined", m.navigator_undefined});
  f.push_back({"replans", m.replans});
  f.push_back(number("planning_cpu_s", m.planning_cpu_s));
  f.push_back(number("mapping_cpu_s", m.mapping_cpu_s));
  f.push_back({"recoveries", m.recoveries});
  f.push_back({"map_cells_known", m.map_cells_known});
  f.push_back(number("diverged_time_s", m.diverged_time_s));
  if (m.diverged_variable.empty())
    f.push_back({"diverged_variable", nullptr});
  else
    f.push_back({"diverged_variable", m.diverged_variable});
  f.push_back({"navigator", m.navigator});
  f.push_back({"controller", m.controller});
  f.push_back({"engine", m.engine});
  f.push_back({"integrator", m.integrator});
  return f;
}

bool is_wall_clock_metric(std::string_view name) {
  return name == "wall_time_s" || name == "real_time_factor" || name == "cpu_time_s" ||
         name == "planning_cpu_s" || name == "mapping_cpu_s";
}

namespace {

nlohmann::ordered_json to_json(const MetricValue& value) {
  return std::visit(
      [](const auto& v) -> nlohmann::ordered_json {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::nullptr_t>)
          return nullptr;
        else
          return v;
      },
      value);
}

nlohmann::ordered_json metrics_object(const Metrics& m) {
  nlohmann::ordered_json object = nlohmann::ordered_json::object();
  for (const MetricField& field : metric_fields(m)) {
    if (field.name.rfind("rms_center_deviation_m.", 0) == 0) continue;  // under "regions"
    object[field.name] = to_json(field.value);
  }
  nlohmann::ordered_json regions = nlohmann::ordered_json::object();
  for (const RegionDeviation& r : m.regions) {
    nlohmann::ordered_json entry = nlohmann::ordered_json::object();
    entry["rms_center_deviation_m"] =
        std::isfinite(r.rms_center_deviation_m) ? nlohmann::ordered_json(r.rms_center_deviation_m) : nullptr;
    entry["samples"] = r.samples;
    regions[r.name] = entry;
  }
  object["regions"] = regions;
  return object;
}

void append_number(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
    return;
  }
  if (value == 0.0) value = 0.0;  // no "-0"
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 10);
  out.append(buffer, ec == std::errc() ? end : buffer);
}

}  // namespace

std::string metrics_json(const Metrics& metrics) { return metrics_object(metrics).dump(2) + "\n"; }

std::string map_json(const nav::MapSnapshot& map) {
  std::string out = "{\n  \"time_s\": ";
  append_number(out, map.time);
  out += ",\n  \"resolution_m\": ";
  append_number(out, map.resolution);
  out += ",\n  \"origin\": {\"x\": ";
  append_number(out, map.origin.x);
  out += ", \"y\": ";
  append_number(out, map.origin.y);
  out += "},\n  \"width\": " + std::to_string(map.width) + ",\n  \"height\": " + std::to_string(map.height) +
         ",\n  \"known_cells\": " + std::to_string(map.known_cells) + ",\n  \"occupied\": [";
  // [column, row] pairs, twelve to a line.
  for (std::size_t i = 0; i < map.occupied.size(); ++i) {
    out += i == 0 ? "\n    " : (i % 12 == 0 ? ",\n    " : ", ");
    out += "[" + std::to_string(map.column(map.occupied[i])) + ", " +
           std::to_string(map.row(map.occupied[i])) + "]";
  }
  out += map.occupied.empty() ? "],\n  \"path\": [" : "\n  ],\n  \"path\": [";
  for (std::size_t i = 0; i < map.path.size(); ++i) {
    out += i == 0 ? "\n    [" : (i % 6 == 0 ? ",\n    [" : ", [");
    append_number(out, map.path[i].x);
    out += ", ";
    append_number(out, map.path[i].y);
    out += "]";
  }
  out += map.path.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

std::string comparison_json(std::span<const std::pair<std::string, const Metrics*>> runs) {
  nlohmann::ordered_json object = nlohmann::ordered_json::object();
  for (const auto& [name, metrics] : runs) object[name] = metrics_object(*metrics);
  return object.dump(2) + "\n";
}

std::vector<std::string> trace_columns(std::span<const std::string> input_names) {
  std::vector<std::string> columns{"t",
                                   "x",
                                   "y",
                                   "yaw",
                                   "speed",
                                   "lateral_speed",
                                   "yaw_rate",
                                   "omega_right",
                                   "omega_left",
                                   "omega_cmd_right",
                                   "omega_cmd_left",
                                   "slip_right",
                                   "slip_left",
                                   "slip_angle_right",
                                   "slip_angle_left",
                                   "fx_right",
                                   "fx_left",
                                   "fy_right",
                                   "fy_left",
                                   "fz_right",
                                   "fz_left"};
  for (const std::string& name : input_names) columns.push_back(name);
  for (const char* name : {"speed_ref", "yaw_rate_ref", "mu", "mu_estimate", "clearance", "contacts",
                           "goal_x", "goal_y", "nav_state"})
    columns.emplace_back(name);
  return columns;
}

std::string trace_csv(const RunResult& result) {
  std::string out;
  const std::vector<std::string> columns = trace_columns(result.input_names);
  const std::size_t inputs = result.input_names.size();
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  out += '\n';
  out.reserve(out.size() + result.trace.size() * 36 * 12);
  for (std::size_t row = 0; row < result.trace.size(); ++row) {
    const TraceRow& r = result.trace[row];
    const double values[] = {r.t,
                             r.x,
                             r.y,
                             r.yaw,
                             r.speed,
                             r.lateral_speed,
                             r.yaw_rate,
                             r.omega_right,
                             r.omega_left,
                             r.omega_cmd_right,
                             r.omega_cmd_left,
                             r.slip_right,
                             r.slip_left,
                             r.slip_angle_right,
                             r.slip_angle_left,
                             r.fx_right,
                             r.fx_left,
                             r.fy_right,
                             r.fy_left,
                             r.fz_right,
                             r.fz_left};
    for (std::size_t i = 0; i < std::size(values); ++i) {
      if (i) out += ',';
      append_number(out, values[i]);
    }
    for (std::size_t i = 0; i < inputs; ++i) {
      out += ',';
      const std::size_t at = row * inputs + i;
      append_number(out, at < result.trace_inputs.size() ? result.trace_inputs[at] : 0.0);
    }
    const double tail[] = {r.speed_ref, r.yaw_rate_ref, r.mu, r.mu_estimate, r.clearance};
    for (double value : tail) {
      out += ',';
      append_number(out, value);
    }
    out += ',';
    out += std::to_string(r.contacts);
    out += ',';
    append_number(out, r.goal_x);
    out += ',';
    append_number(out, r.goal_y);
    out += ',';
    out += nav::name_of(r.nav_state);
    out += '\n';
  }
  return out;
}

void write_run_outputs(const std::filesystem::path& directory, const Scenario& resolved,
                       const RunResult& result, const nav::NavigatorSpec* navigator) {
  ensure_directory(directory);
  // All are complete strings before the first rename: a failure leaves the old files.
  const std::string metrics = metrics_json(result.metrics);
  Scenario as_run = resolved;
  std::string navigator_text;
  if (navigator) {
    navigator_text = nav::to_json_text(*navigator, directory);
    std::error_code error;
    const std::filesystem::path file = std::filesystem::absolute(directory / "navigator.json", error);
    as_run.navigator = (error ? directory / "navigator.json" : file).lexically_normal().string();
  }
  const std::string scenario = to_json_text(as_run, directory);
  const std::string trace = result.trace.empty() ? std::string() : trace_csv(result);
  const std::string map = result.map ? map_json(*result.map) : std::string();
  if (!trace.empty()) write_file_atomic(directory / "trace.csv", trace);
  if (result.map) write_file_atomic(directory / "map.json", map);
  if (navigator) write_file_atomic(directory / "navigator.json", navigator_text);
  write_file_atomic(directory / "scenario.json", scenario);
  write_file_atomic(directory / "metrics.json", metrics);
  // A map.json left by an earlier run with a map would sit beside metrics it does not belong to.
  if (!result.map) {
    std::error_code ignored;
    std::filesystem::remove(directory / "map.json", ignored);
  }
}

}  // namespace fuzzynav::sim
