// SPDX-License-Identifier: GPL-3.0-or-later
// Random rulebase models and inputs for the differential tests against fuzzylite.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::test {

using Rng = std::mt19937_64;

// A random term of any type except Linear and Constant (the membership-function types), with
// parameters spread over [lo, hi] and an occasional degenerate choice (zero width, equal
// vertices, a height below 1).
fuzzy::TermShape random_shape(Rng& rng, double lo, double hi);

// A random term of any type usable in an output variable of the given kind of engine.
// Takagi-Sugeno outputs get Constant and Linear terms (Linear over `inputs` input variables)
// and now and then a monotonic one,
// Tsukamoto outputs get monotonic terms.
enum class OutputKind { Mamdani, TakagiSugeno, Tsukamoto };
fuzzy::TermShape random_output_shape(Rng& rng, OutputKind kind, double lo, double hi, std::size_t inputs);

// Points at which to test a term: its parameters (and points within 1e-7, 5e-7, 2e-6 of
// them, where fuzzylite's 1e-6 comparison tolerance decides), uniform points over the range
// widened by 20 % on each side, and NaN and +-inf.
std::vector<double> characteristic_points(Rng& rng, const fuzzy::TermShape& shape, double lo, double hi);

// What random_engine may add beyond the classic term types and input propositions.
struct RandomEngineOptions {
  // Output variables in antecedents (fuzzylite's chained inference), 30 % of the propositions.
  bool chained = false;
  // Function terms (random formulas over x, the inputs and the outputs, with every operator
  // and function of fuzzylite's formula language, printed with minimal parentheses so that
  // fuzzylite's precedence decides) among the input and output terms.
  bool functions = false;
};

// A random engine: 1-4 inputs, 1-3 outputs, 1-12 rules with random hedges, parentheses,
// weights, operators, activation methods and defuzzifiers.
fuzzy::EngineModel random_engine(Rng& rng, const RandomEngineOptions& options = {});

// A random formula: its program and its text in fuzzylite's language (the same tree). The
// value is clamped into [0, 1] when `bounded` (a membership function), else left as is.
fuzzy::Function random_function(Rng& rng, std::size_t inputs, std::size_t outputs, bool bounded);

// A random input vector for `model`: mostly inside the ranges, partly outside, rarely NaN/inf.
std::vector<double> random_inputs(Rng& rng, const fuzzy::EngineModel& model);

}  // namespace fuzzynav::test
