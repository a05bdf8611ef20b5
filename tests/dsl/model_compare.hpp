// SPDX-License-Identifier: GPL-3.0-or-later
// Structural comparison of two rulebase models, for round-trip tests: every name, number
// (exactly; NaN equals NaN), setting and rule, in order.
#pragma once

#include <string>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::test {

// Empty when the models are equal; otherwise the path and values of the first difference,
// e.g. "inputs[0].terms[1].shape: Gaussian 0 0.25 vs Gaussian 0 0.3".
std::string model_difference(const fuzzy::EngineModel& a, const fuzzy::EngineModel& b,
                             bool compare_rule_text = true);

std::string read_file(const std::string& path);

}  // namespace fuzzynav::test
