// SPDX-License-Identifier: GPL-3.0-or-later
// report.html of `fuzzynav run`: one self-contained page (report/html_report.hpp) with the run's
// facts, the map of its path (the reference point's trace, collisions and, for a navigator with
// layers, the occupied cells of its map, its last planned path and its sub-goals:
// report/navigation_layers.hpp), speed and yaw rate against the commands, and every metric.
#pragma once

#include <string>

#include "experiment/prepared_run.hpp"
#include "sim/output.hpp"
#include "sim/run.hpp"
#include "sim/run_output.hpp"

namespace fuzzynav::experiment {

// A metric for a table: "-" for none, yes/no, a number with a precision that suits the metric.
std::string metric_text(const sim::MetricField& field);

// The page for a run of `prepared` (`scenario_path` as the user gave it).
std::string run_report_html(const std::string& scenario_path, const PreparedRun& prepared,
                            const sim::RunResult& result);

}  // namespace fuzzynav::experiment
