// SPDX-License-Identifier: GPL-3.0-or-later
// Inputs and outputs by name, beside the positional API of engine.hpp (model order).
//
//   const fuzzy::Engine engine = fuzzy::compile(model);
//   fuzzy::Workspace workspace(engine);
//   // Convenient (allocates): names in, names out.
//   const fuzzy::NamedValues out = fuzzy::evaluate(engine, {{"course", 0.3}, {"motion", 1.0}, ...},
//   workspace); double speed = out.at("speed");
//   // In a control loop (allocates nothing): resolve the names once, then use indices.
//   const std::size_t course = fuzzy::input_index(engine, "course");  // throws UnknownVariable
//   inputs[course] = 0.3;  fuzzy::evaluate(engine, inputs, workspace, outputs);
//
// Names are matched exactly (case-sensitive), as in the rulebase files.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy {

// A name that is not one of the engine's variables, or a set of named inputs that is not the
// engine's inputs (one missing, one unknown); the message names them and lists the valid names.
struct UnknownVariable : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Values by variable name (ordered; heterogeneous lookup: find("speed") needs no std::string).
using NamedValues = std::map<std::string, double, std::less<>>;

// The index of the input (output) called `name`, or nullopt.
std::optional<std::size_t> find_input(const EngineModel& model, std::string_view name) noexcept;
std::optional<std::size_t> find_output(const EngineModel& model, std::string_view name) noexcept;

// The same, throwing UnknownVariable ("'cours' is not an input of 'rodic_mester'; its inputs
// are: course, proximityFwd, ...").
std::size_t input_index(const Engine& engine, std::string_view name);
std::size_t output_index(const Engine& engine, std::string_view name);

// The input vector in model order from values by name: every input must be given, and no
// other name (UnknownVariable lists what is missing or unknown).
std::vector<double> input_vector(const Engine& engine, const NamedValues& inputs);

// The outputs (model order, one per output variable) by name.
NamedValues named_outputs(const Engine& engine, std::span<const double> outputs);

// evaluate() by name: input_vector, evaluate, named_outputs (allocates; the positional
// evaluate() is the one for control loops).
NamedValues evaluate(const Engine& engine, const NamedValues& inputs, Workspace& workspace);

}  // namespace fuzzynav::fuzzy
