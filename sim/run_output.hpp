// SPDX-License-Identifier: GPL-3.0-or-later
// What a run writes: metrics.json, trace.csv and the resolved scenario (every file atomically,
// through sim/output.hpp), and the metric list that tables and JSON share.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "sim/run.hpp"
#include "sim/scenario.hpp"

namespace fuzzynav::sim {

// One metric: its metrics.json name and value (nullptr_t for a JSON null: a NaN number).
using MetricValue = std::variant<std::nullptr_t, bool, long, double, std::string>;
struct MetricField {
  std::string name;
  MetricValue value;
};

// Every metric in metrics.json order (the list first). Region deviations appear as
// "rms_center_deviation_m.<region>".
std::vector<MetricField> metric_fields(const Metrics& metrics);

// The metrics that depend on the clock (wall_time_s, real_time_factor, cpu_time_s): left out when
// comparing two runs' metrics.
bool is_wall_clock_metric(std::string_view name);

// Removes the clock-dependent metrics from a JSON object of metrics (an nlohmann::json or
// ordered_json, e.g. a runs.jsonl record), to compare runs that must agree.
template <typename JsonObject>
void strip_clock_fields(JsonObject& object) {
  for (auto it = object.begin(); it != object.end();) {
    if (is_wall_clock_metric(it.key()))
      it = object.erase(it);
    else
      ++it;
  }
}

// metrics.json: one JSON object, two-space indented, in metric_fields order; "regions" is an
// object {name: {"rms_center_deviation_m", "samples"}}.
std::string metrics_json(const Metrics& metrics);

// {"<name>": metrics, ...} in the given order (comparison.json of `fuzzynav compare`).
std::string comparison_json(std::span<const std::pair<std::string, const Metrics*>> runs);

// map.json: the navigator's map at the end of the run (docs/map.schema.json): the occupied
// cells as [column, row] of the grid (origin, resolution_m, width, height), the last planned path
// as [x, y] points. Numbers as trace.csv writes them (the same run gives the same bytes).
std::string map_json(const nav::MapSnapshot& map);

// trace.csv: a header line, then one line per TraceRow. Numbers are written with std::to_chars
// (locale-free, 10 significant digits), so the same run gives the same bytes.
std::string trace_csv(const RunResult& result);

// The trace.csv column names, in order, for a rulebase with these inputs (RunResult::input_names).
std::vector<std::string> trace_columns(std::span<const std::string> input_names);

// Writes DIR/metrics.json, DIR/trace.csv (if the run has a trace), DIR/map.json (if the run
// has a map snapshot: a traced run of a navigator that maps), DIR/navigator.json (the
// navigator, every default filled in, when given) and DIR/scenario.json (the resolved scenario,
// paths relative to DIR; its navigator is DIR/navigator.json), so that `fuzzynav run
// DIR/scenario.json` repeats the run. Throws OutputError naming a file that cannot be written;
// a file already there is replaced only once its new content is complete.
void write_run_outputs(const std::filesystem::path& directory, const Scenario& resolved,
                       const RunResult& result, const nav::NavigatorSpec* navigator = nullptr);

}  // namespace fuzzynav::sim
