// SPDX-License-Identifier: GPL-3.0-or-later
// The outputs computed from a sweep's records: DIR/summary.csv (one row per record, the point
// first) and DIR/report.html (each metric against the first option's values, a line per
// controller, a chart per value of the second option; the dynamic/kinematic trip-time ratio),
// with every chart also as DIR/figures/NAME.svg (docs/benchmarks.md, "Sweeps").
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "experiment/records.hpp"
#include "experiment/sweep.hpp"

namespace fuzzynav::experiment {

// summary.csv's text (RFC 4180 quoting; empty cells for nulls).
std::string sweep_summary_csv(const SweepPlan& plan, const std::vector<RunRecord>& sorted_records);

void write_sweep_outputs(const std::filesystem::path& directory, const SweepPlan& plan,
                         const std::vector<RunRecord>& sorted_records);

}  // namespace fuzzynav::experiment
