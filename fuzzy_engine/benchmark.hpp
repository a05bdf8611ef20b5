// SPDX-License-Identifier: GPL-3.0-or-later
// The native engine against fuzzylite 6 on the same random inputs, in the same run: what
// `fuzzynav bench-engine` reports (docs/performance.md). Private to the program and the
// benchmarks (it pulls in fuzzylite through fuzzylite_bridge).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy {

struct BenchmarkOptions {
  long evaluations = 20000;
  std::uint64_t seed = 1;
  // The smallest number of evaluations per timed batch of one engine (batches alternate); the
  // batches grow so that a native batch takes >= 50 us, as long as there are >= 5 of them.
  long batch = 200;
};

// What kind of inference a model does: Mamdani (every enabled output has an integral
// defuzzifier), TakagiSugeno (weighted defuzzifiers over Constant, Linear and Function terms),
// Tsukamoto (weighted over monotonic terms), or hybrid (several kinds).
std::string inference_kind(const EngineModel& model);

struct BenchmarkRecord {
  std::string kind;  // inference_kind
  std::size_t inputs = 0, outputs = 0, terms = 0, rules = 0;
  long evaluations = 0;
  long batch = 0;  // evaluations per timed batch
  // Medians over batches of the thread CPU time per evaluation, and of the wall clock.
  double native_ns = 0, fuzzylite_ns = 0, native_wall_ns = 0, fuzzylite_wall_ns = 0;
  double speedup = 0;  // fuzzylite_ns / native_ns
  // Largest difference between the engines' outputs, and outputs NaN in one engine only.
  // Not compared (nullopt) for a model with MATLAB semantics: fuzzylite evaluates its own.
  std::optional<double> max_abs_diff;
  long nan_mismatches = 0;
  bool fuzzylite_threw = false;
};

// Times `model` natively and with fuzzylite (built from `fll_text` by its FllImporter when
// given, else from the model). Throws CompileError / FuzzyliteError for a model either engine
// cannot take.
BenchmarkRecord benchmark_against_fuzzylite(const EngineModel& model, std::string_view fll_text,
                                            const BenchmarkOptions& options);

}  // namespace fuzzynav::fuzzy
