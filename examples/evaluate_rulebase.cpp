// SPDX-License-Identifier: GPL-3.0-or-later
// docs/library.md, "Load, validate, compile, evaluate": a rulebase file through the library.
//
//   evaluate_rulebase RULEBASE     (e.g. rulebases/rodic_mester.fll)
//
// Loads the file (any of .fll, .json, .fis, .fcl), prints its diagnostics, compiles it, and
// evaluates it three ways: by name, by index (the control-loop form, no allocation), and with
// a trace of every rule's degree. Each input is set to the middle of its range.
#include <cstdio>
#include <iostream>
#include <optional>
#include <vector>

#include <dsl/rulebase.hpp>
#include <fuzzy_engine/engine.hpp>
#include <fuzzy_engine/variables.hpp>

namespace fz = fuzzynav::fuzzy;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: evaluate_rulebase RULEBASE\n");
    return 2;
  }
  // 1. Load and validate: every error and warning as FILE:LINE:COL, the model iff no error.
  const fuzzynav::dsl::LoadResult loaded = fuzzynav::dsl::load_rulebase(argv[1]);
  std::cerr << fuzzynav::dsl::format(loaded.diagnostics);
  if (!loaded.model) return 1;
  const fz::EngineModel& model = *loaded.model;

  // 2. Compile (throws fz::CompileError for what the engine cannot evaluate).
  std::optional<fz::Engine> compiled;
  try {
    compiled = fz::compile(model);
  } catch (const fz::CompileError& e) {
    std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
    return 1;
  }
  const fz::Engine& engine = *compiled;  // immutable, shareable between threads
  fz::Workspace workspace(engine);       // the mutable part: one per thread / controller instance

  // 3. By name (allocates: for tools and tests).
  fz::NamedValues named;
  for (const fz::InputVariable& in : model.inputs) named[in.name] = 0.5 * (in.minimum + in.maximum);
  const fz::NamedValues out = fz::evaluate(engine, named, workspace);
  for (const auto& [name, value] : out) std::printf("by name:  %s = %.6f\n", name.c_str(), value);

  // 4. By index (allocates nothing: the form for a control loop). Resolve names once.
  std::vector<double> inputs = fz::input_vector(engine, named), outputs(engine.output_count());
  const std::size_t first_output = fz::output_index(engine, model.outputs.front().name);
  workspace.reset();
  fz::evaluate(engine, inputs, workspace, outputs);
  std::printf("by index: outputs[%zu] = %.6f\n", first_output, outputs[first_output]);
  if (outputs[first_output] != out.at(model.outputs.front().name)) return 1;  // the same evaluation

  // 5. Trace: every rule's activation degree and what each output aggregated.
  fz::Trace trace;
  workspace.reset();
  fz::evaluate(engine, inputs, workspace, outputs, trace);
  for (const fz::RuleTrace& rule : trace.rules)
    if (rule.fired)
      std::printf("fired:    block %zu rule %zu: %.4f  %s\n", rule.block + 1, rule.rule + 1,
                  rule.activation_degree, model.rule_blocks[rule.block].rules[rule.rule].text.c_str());
  return 0;
}
