// SPDX-License-Identifier: GPL-3.0-or-later
// One interface over the two ways to evaluate a rulebase: the native compiled engine and
// fuzzylite 6 (the reference), so that the simulation, `eval` and the benchmarks can run on
// either by name ("native" | "fuzzylite").
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy {

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // inputs in the model's input order; one value per output variable (NaN where undefined).
  // Keeps lock-previous state between calls, like one fuzzylite engine.
  virtual void evaluate(std::span<const double> inputs, std::span<double> outputs) = 0;
  // Rows one after the other: `inputs` holds rows x input_count() values, `outputs` receives
  // rows x output_count() values, as that many evaluate() calls would (the native backend
  // evaluates them with fuzzy::evaluate_batch, doing the per-call work once).
  virtual void evaluate_rows(std::span<const double> inputs, std::span<double> outputs) {
    const std::size_t ni = input_count(), no = output_count();
    const std::size_t rows = ni > 0 ? inputs.size() / ni : (no > 0 ? outputs.size() / no : 0);
    for (std::size_t r = 0; r < rows && (r + 1) * no <= outputs.size(); ++r)
      evaluate(inputs.subspan(r * ni, ni), outputs.subspan(r * no, no));
  }
  virtual void reset() = 0;                              // forget previous values
  virtual std::unique_ptr<Evaluator> clone() const = 0;  // a fresh one, e.g. for another thread
  virtual std::string_view backend() const = 0;          // "native" or "fuzzylite"
  virtual std::size_t input_count() const = 0;
  virtual std::size_t output_count() const = 0;
};

// The backends make_evaluator knows, in order: "native", "fuzzylite".
std::span<const std::string_view> evaluator_backends();

// An evaluator of `model`. For "fuzzylite", when `fll_source` is given (the rulebase file's
// FLL text) it is handed to fuzzylite's own FllImporter (and must describe the same variables
// as `model`); otherwise fuzzylite's engine is built from the model through its API.
// Throws std::invalid_argument for an unknown backend (the message lists the known ones),
// CompileError or FuzzyliteError for a model the backend cannot take.
std::unique_ptr<Evaluator> make_evaluator(std::string_view backend, const EngineModel& model,
                                          std::string_view fll_source = {});

}  // namespace fuzzynav::fuzzy
