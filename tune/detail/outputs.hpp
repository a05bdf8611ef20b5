// SPDX-License-Identifier: GPL-3.0-or-later
// What run_tune writes besides the histories (internal to the tune module).
#pragma once

#include <string>
#include <vector>

#include "dsl/rulebase.hpp"
#include "fuzzy_engine/model.hpp"
#include "tune/parameters.hpp"
#include "tune/tune.hpp"

namespace fuzzynav::tune::detail {

// Everything the writers and the report need about a finished run.
struct RunView {
  const TuneRequest& request;
  const TuneResult& result;
  const ParameterSpace& space;
  const fuzzy::EngineModel& tuned_model;
};

// The rulebase text in RULEBASE's format with the tuning recorded (FLL and .fis: comment lines
// at the top; JSON: properties.tune). Throws TuneError when the format cannot hold the model.
std::string rulebase_text(const fuzzy::EngineModel& model, dsl::Format format, const TuneRequest& request,
                          const TuneResult& result, std::size_t evaluation);

std::string tune_json(const RunView& view);
std::string pareto_jsonl(const RunView& view);
std::string report_html(const RunView& view);

// "trip_time_s (minimize)"
std::string objective_label(const ObjectiveSpec& objective);
// The free parameters' initial and tuned values.
struct ParameterRow {
  std::string name;
  double initial, tuned, lower, upper;
};
std::vector<ParameterRow> parameter_rows(const RunView& view);

}  // namespace fuzzynav::tune::detail
