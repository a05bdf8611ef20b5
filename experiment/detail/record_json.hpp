// SPDX-License-Identifier: GPL-3.0-or-later
// The JSON object of a run record (not installed: nlohmann stays out of the public headers).
// run_record_line writes it; the sweep's records put their own fields first.
#pragma once

#include <nlohmann/json.hpp>

#include "experiment/runner.hpp"

namespace fuzzynav::experiment::detail {

using RecordJson = nlohmann::ordered_json;

// world, world_index, group, generator, difficulty, seed, controller, mu, success, score,
// optimal_path_length_m, nominal_speed_mps, t_opt_s, the metrics (without "controller"),
// fingerprint.
RecordJson record_object(const sim::SuiteWorld& world, const BatchRun& run, const sim::Metrics& metrics,
                         const BatchContext& context);

// As one line (no newline): invalid UTF-8 replaced, compact.
std::string record_text(const RecordJson& object);

}  // namespace fuzzynav::experiment::detail
