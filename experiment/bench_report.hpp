// SPDX-License-Identifier: GPL-3.0-or-later
// The outputs computed from a bench's records: summary.json, summary.md and report.html
// (docs/benchmarks.md), and the table printed at the end of a bench.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "experiment/inputs.hpp"
#include "experiment/records.hpp"

namespace fuzzynav::experiment {

// Writes DIR/summary.json, DIR/summary.md and DIR/report.html for the records (sorted first).
// With `inputs`, the report shows the `worst_count` worst worlds with the trace of every run made
// on them (made again on `threads` threads: deterministic); without, it lists them only.
void write_bench_outputs(const std::filesystem::path& directory, std::vector<RunRecord>& records,
                         const BenchInputs* inputs, std::size_t worst_count, unsigned threads);

// The per controller x mu table printed at the end of a bench (plain text).
std::string configuration_table(const std::vector<RunRecord>& sorted_records);

// A run's end in words, for captions: "stuck at 12.3 s, 1 collision, 2.1 m short".
std::string outcome_text(const sim::Metrics& metrics);

// Colours for configurations (controller x mu) in charts and maps, in configuration order.
const std::vector<std::string>& configuration_colours();

}  // namespace fuzzynav::experiment
