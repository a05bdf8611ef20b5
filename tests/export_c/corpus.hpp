// SPDX-License-Identifier: GPL-3.0-or-later
// The differential corpus of the exporter's tests: every rulebase in rulebases/, the valid
// rulebases and .fis goldens of tests/dsl/data, random fuzzylite engines
// (tests/fuzzy_engine/random_model.cpp) and random MATLAB-semantics engines derived from them,
// each with a sequence of input vectors; and a harness that exports them all, builds one
// program with a C compiler and compares what it prints with the engine.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "c_toolchain.hpp"
#include "export_c/export_c.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::test {

struct Case {
  std::string label;  // the file, or "random engine #k"
  fuzzy::EngineModel model;
  std::vector<std::vector<double>> inputs;  // evaluated in order, with one state (lock-previous)
};

// The rulebase files of the corpus (rulebases/, tests/dsl/data/valid, tests/dsl/data/fis, and the
// real-world files of tests/corpus/fll, fcl and fis), each
// with `rows` random input vectors (mostly in range, some outside, some NaN and infinite).
std::vector<Case> file_cases(std::size_t rows, std::uint64_t seed);

// `count` random engines with 12 input vectors each; `matlab` derives MATLAB-semantics models;
// `functions`: with Function terms (over x, the inputs and the outputs: fuzzylite semantics).
// `chained`: with output variables in antecedents (fuzzylite's chained inference).
std::vector<Case> random_cases(std::size_t count, std::uint64_t seed, bool matlab, bool functions = false,
                               bool chained = false);

// What the exported code of every case printed, per case and row: the status and the outputs.
struct CRun {
  std::vector<std::vector<int>> status;                   // [case][row]
  std::vector<std::vector<std::vector<double>>> outputs;  // [case][row][output]
  std::vector<std::vector<double>> fresh;                 // [case]: NAME_evaluate on the last row
  std::string error;                                      // non-empty: the build or run failed
};

// Exports every case into `directory` (as m0, m1, ...), writes a driver that includes every
// generated .c file (one translation unit), builds it with `compiler` (strict flags plus
// `flags`) and runs it.
// `portable`: every file is built with NAME_PORTABLE defined (the plain C99 Centroid instead of
// the SSE2/AVX kernels), the path of targets without SSE2.
CRun run_exported(const std::vector<Case>& cases, const std::filesystem::path& directory,
                  const CCompiler& compiler, const std::vector<std::string>& flags,
                  export_c::Precision precision, bool portable = false);

// How far apart two outputs may be: both NaN, or within `relative` x the output's scale (the
// larger of |engine value| and its range width; 1 for an infinite range).
bool agree(double c, double engine, double width, double relative);

// The engine's outputs for a case (rows evaluated in order with one workspace).
std::vector<std::vector<double>> engine_outputs(const Case& c);

}  // namespace fuzzynav::test
