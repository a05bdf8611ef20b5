// SPDX-License-Identifier: GPL-3.0-or-later
#include "fuzzy_engine/variables.hpp"

namespace fuzzynav::fuzzy {
namespace {

template <typename Variables>
std::optional<std::size_t> find(const Variables& variables, std::string_view name) noexcept {
  for (std::size_t i = 0; i < variables.size(); ++i)
    if (variables[i].name == name) return i;
  return std::nullopt;
}

template <typename Variables>
std::string names_of(const Variables& variables) {
  std::string text;
  for (const auto& variable : variables) text += (text.empty() ? "" : ", ") + variable.name;
  return text.empty() ? "(none)" : text;
}

std::string engine_name(const Engine& engine) {
  return engine.model().name.empty() ? "the engine" : "'" + engine.model().name + "'";
}

}  // namespace

std::optional<std::size_t> find_input(const EngineModel& model, std::string_view name) noexcept {
  return find(model.inputs, name);
}

std::optional<std::size_t> find_output(const EngineModel& model, std::string_view name) noexcept {
  return find(model.outputs, name);
}

std::size_t input_index(const Engine& engine, std::string_view name) {
  if (const auto index = find_input(engine.model(), name)) return *index;
  throw UnknownVariable("'" + std::string(name) + "' is not an input of " + engine_name(engine) +
                        "; its inputs are: " + names_of(engine.model().inputs));
}

std::size_t output_index(const Engine& engine, std::string_view name) {
  if (const auto index = find_output(engine.model(), name)) return *index;
  throw UnknownVariable("'" + std::string(name) + "' is not an output of " + engine_name(engine) +
                        "; its outputs are: " + names_of(engine.model().outputs));
}

std::vector<double> input_vector(const Engine& engine, const NamedValues& inputs) {
  const EngineModel& model = engine.model();
  std::vector<double> vector(model.inputs.size());
  std::string unknown, missing;
  for (const auto& [name, value] : inputs) {
    if (const auto index = find_input(model, name))
      vector[*index] = value;
    else
      unknown += (unknown.empty() ? "'" : ", '") + name + "'";
  }
  for (const InputVariable& in : model.inputs)
    if (inputs.find(in.name) == inputs.end()) missing += (missing.empty() ? "'" : ", '") + in.name + "'";
  if (!unknown.empty() || !missing.empty()) {
    std::string message;
    if (!unknown.empty())
      message = unknown + (unknown.find(',') == std::string::npos ? " is not an input" : " are not inputs");
    if (!missing.empty()) message += (message.empty() ? "" : "; ") + std::string("no value for ") + missing;
    throw UnknownVariable(message + " (the inputs of " + engine_name(engine) + ": " + names_of(model.inputs) +
                          ")");
  }
  return vector;
}

NamedValues named_outputs(const Engine& engine, std::span<const double> outputs) {
  NamedValues named;
  const EngineModel& model = engine.model();
  for (std::size_t o = 0; o < model.outputs.size() && o < outputs.size(); ++o)
    named.emplace(model.outputs[o].name, outputs[o]);
  return named;
}

NamedValues evaluate(const Engine& engine, const NamedValues& inputs, Workspace& workspace) {
  const std::vector<double> in = input_vector(engine, inputs);
  std::vector<double> out(engine.output_count());
  evaluate(engine, in, workspace, out);
  return named_outputs(engine, out);
}

}  // namespace fuzzynav::fuzzy
