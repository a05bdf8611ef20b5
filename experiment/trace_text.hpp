// SPDX-License-Identifier: GPL-3.0-or-later
// How an evaluation of a rulebase is printed: `fuzzynav eval [--trace]` and `fuzzynav explain`
// print the same text (inputs with their terms' degrees, every rule's activation, the outputs
// with their activated terms).
#pragma once

#include <span>
#include <string>

#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::experiment {

// "nan", "inf", "-inf", or the shortest text that reads back as the same double.
std::string shortest_number(double value);

// The rule as its file wrote it, else in fuzzylite's syntax.
std::string rule_text(const fuzzy::EngineModel& model, const fuzzy::Rule& rule);

// The outputs, one "name = value" line each; with a trace also the inputs and the rules.
std::string evaluation_text(const fuzzy::EngineModel& model, std::span<const double> outputs,
                            const fuzzy::Trace* trace);

}  // namespace fuzzynav::experiment
