// SPDX-License-Identifier: GPL-3.0-or-later
// The compiled fuzzy engine: an immutable `Engine` built once from an `EngineModel`, a
// per-thread `Workspace`, and `evaluate`, which allocates nothing and never throws.
//
//   const fuzzy::Engine engine = fuzzy::compile(model);   // throws fuzzy::CompileError
//   fuzzy::Workspace workspace(engine);                    // one per thread
//   fuzzy::evaluate(engine, inputs, workspace, outputs);   // inputs/outputs in model order
//
// Semantics are fuzzylite 6's (model.semantics == Semantics::Fuzzylite) or MATLAB/Octave
// evalfis's (Semantics::Matlab); docs/engine.md lists the details and fuzzylite's surprises.
// One Engine serves any number of threads at once; a Workspace holds everything an evaluation
// writes, including the `lock-previous` state of the outputs, so use one per thread (and per
// independent simulation: the previous values belong to one run).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy {

// A model the engine cannot compile: an index out of range, a malformed antecedent program, a
// missing operator that fuzzylite would need (it would throw during evaluation), an absurd
// resolution, unsorted Discrete points, a non-finite rule weight. The message names the
// variable, term or rule.
struct CompileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace detail {
struct CompiledEngine;
}

class Engine {
 public:
  // Compiles `model`; throws CompileError. The Engine keeps a copy of the model.
  static Engine compile(const EngineModel& model);

  const EngineModel& model() const noexcept;
  std::size_t input_count() const noexcept;
  std::size_t output_count() const noexcept;
  std::size_t rule_count() const noexcept;  // over all rule blocks, in block order

  const detail::CompiledEngine& compiled() const noexcept { return *compiled_; }

 private:
  explicit Engine(std::shared_ptr<const detail::CompiledEngine> compiled);
  std::shared_ptr<const detail::CompiledEngine> compiled_;
  friend class Workspace;
};

inline Engine compile(const EngineModel& model) { return Engine::compile(model); }

// Scratch memory and state of evaluations of one Engine (sized once, here).
class Workspace {
 public:
  explicit Workspace(const Engine& engine);

  // Forgets the outputs' previous values (`lock-previous`), as a fresh fuzzylite engine.
  void reset() noexcept;

  // Whether this workspace was made for `engine` (or a copy of it).
  bool belongs_to(const Engine& engine) const noexcept { return engine.compiled_.get() == engine_.get(); }

 private:
  std::shared_ptr<const detail::CompiledEngine> engine_;
  std::vector<double> reals_;
  std::vector<std::int32_t> integers_;
  friend struct WorkspaceAccess;
};

// Evaluates the engine: `inputs` in the model's input order, `outputs` receives one value per
// output variable (NaN where fuzzylite gives NaN: no rule fired and `default: nan`, an
// infinite output range, a disabled output). A missing input (inputs shorter than the
// engine's) counts as NaN; outputs beyond outputs.size() are not written. A workspace that
// does not belong to `engine` gives NaN outputs. Allocates nothing, throws nothing.
void evaluate(const Engine& engine, std::span<const double> inputs, Workspace& workspace,
              std::span<double> outputs) noexcept;

// Evaluates input rows one after the other, as that many evaluate() calls would (lock-previous
// state carries from row to row), with the per-call work done once: `inputs` holds the rows one
// after the other (rows x input_count() values), `outputs` receives rows x output_count()
// values. rows = inputs.size() / input_count() (for an engine without inputs, outputs.size() /
// output_count()); rows beyond what `outputs` holds are not evaluated. Returns the number of
// rows evaluated. Allocates nothing, throws nothing.
std::size_t evaluate_batch(const Engine& engine, std::span<const double> inputs, Workspace& workspace,
                           std::span<double> outputs) noexcept;

// ---------------------------------------------------------------------------------------------
// Trace mode (not on the hot path: it allocates): everything an evaluation computed.

struct RuleTrace {
  std::size_t block = 0;           // index into model.rule_blocks
  std::size_t rule = 0;            // index into that block's rules
  double activation_degree = 0.0;  // weight x antecedent (Proportional: normalized); 0 if not computed
  bool fired = false;              // whether the rule modified its consequents' fuzzy outputs
};

struct ActivatedTermTrace {
  std::size_t term = 0;  // index into the output variable's terms
  double degree = 0.0;   // after the consequent's hedges
};

struct OutputTrace {
  std::vector<ActivatedTermTrace> activated;  // in the order the rules activated them
  // For integral defuzzifiers (Centroid, Bisector, *OfMaximum): the aggregated fuzzy set at
  // the defuzzifier's sample points; empty for the weighted defuzzifiers.
  std::vector<double> x;
  std::vector<double> membership;
  bool defuzzified = false;  // false: no term was activated, value is the default/previous
  double value = 0.0;        // what evaluate() returned
};

struct Trace {
  std::vector<double> inputs;                      // after lock-range clamping
  std::vector<std::vector<double>> input_degrees;  // [input][term] membership (all terms)
  std::vector<RuleTrace> rules;                    // every rule, block by block
  std::vector<OutputTrace> outputs;
};

// Same as evaluate() (same state changes in the workspace), and fills `trace`.
void evaluate(const Engine& engine, std::span<const double> inputs, Workspace& workspace,
              std::span<double> outputs, Trace& trace);

}  // namespace fuzzynav::fuzzy
