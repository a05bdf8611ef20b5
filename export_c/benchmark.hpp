// SPDX-License-Identifier: GPL-3.0-or-later
// The exported C of a rulebase timed against the native engine, in one run: what
// `fuzzynav bench-engine --c` adds to its report (docs/performance.md). The model is exported
// (generate()), compiled by a C compiler found at run time (CC, else cc, gcc, clang) into a
// shared object with -std=c99 -O2 (the release build's optimisation of exported code is -O3:
// bench/bench_export_c), loaded with dlopen and evaluated on the same random inputs as the
// engine, batch by batch in turn. Nothing of it is left on disk.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::export_c {

struct CBenchmarkOptions {
  long evaluations = 20000;
  std::uint64_t seed = 1;  // the random inputs: as fuzzy::benchmark_against_fuzzylite draws them
  long batch = 200;        // the smallest batch; batches grow so that a native batch takes >= 50 us
  std::string compiler;    // empty: $CC, else the first of cc, gcc, clang that runs
};

struct CBenchmarkRecord {
  std::string compiler;  // the command that built the shared object
  long evaluations = 0, batch = 0;
  // Medians over batches of the thread CPU time (and of the wall clock) per evaluation: the
  // exported C (NAME_evaluate_state, one state for the run) and the engine, interleaved.
  double c_ns = 0, native_ns = 0, c_wall_ns = 0, native_wall_ns = 0;
  double speedup_vs_native = 0;  // native_ns / c_ns
  // Largest |C - engine| over the outputs, and outputs NaN in one of them only.
  double max_abs_diff = 0;
  long nan_mismatches = 0;
};

// What went wrong building or loading the C (no compiler, a compile error with its log, dlopen).
struct CBenchmarkError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws ExportError / fuzzy::CompileError for a model that cannot be exported, CBenchmarkError.
CBenchmarkRecord benchmark_exported_c(const fuzzy::EngineModel& model, const CBenchmarkOptions& options);

}  // namespace fuzzynav::export_c
