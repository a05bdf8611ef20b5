// SPDX-License-Identifier: GPL-3.0-or-later
// The vehicle file (scenarios/vehicles/*.json): every value as {"value": X, "unit": "U"}.
// Unknown keys, missing values, wrong units and physically impossible values are reported
// at FILE:LINE:COL with their JSON path (see docs/model.md, "Vehicle file").
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/diagnostic.hpp"
#include "vehicle/params.hpp"

namespace fuzzynav::vehicle {

struct ParamsLoad {
  std::optional<Params> params;                 // set only when there is no error
  std::vector<common::Diagnostic> diagnostics;  // errors name the file, line, column and JSON path
  bool ok() const { return params.has_value(); }
};

// Parses the text of a vehicle file; `file_name` is used in the diagnostics.
ParamsLoad parse_params(std::string_view text, const std::string& file_name);
// Reads the file (at most common::kMaxTextFileBytes, JSON nested at most common::kMaxJsonDepth).
ParamsLoad load_params_file(const std::string& path);

// The vehicle file for `params` (SI units), which parse_params reads back to the same values.
std::string params_to_json(const Params& params, std::string_view name);

}  // namespace fuzzynav::vehicle
