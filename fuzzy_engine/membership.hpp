// SPDX-License-Identifier: GPL-3.0-or-later
// Membership degree of a single term, as fuzzylite 6 computes it (the engine, `test-mf` and
// the plots use this one function). See detail/term_membership.hpp for the conventions.
#pragma once

#include <span>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy {

// The membership of `x` in `shape`. `inputs` are the engine's input values in model order
// (after lock-range clamping); only Linear reads them, every other type ignores them.
// A NaN x gives NaN (except for Constant and Linear, which do not depend on x).
double membership(const TermShape& shape, double x, std::span<const double> inputs = {}) noexcept;
// The same, for a Function term that reads output variables: `outputs` are their values at
// that moment (fuzzylite's OutputVariable::getValue(); a missing one reads as NaN).
double membership(const TermShape& shape, double x, std::span<const double> inputs,
                  std::span<const double> outputs) noexcept;

// The value fuzzylite's Tsukamoto defuzzification takes for a term activated to `degree`:
// for the monotonic types (Concave, Ramp, Sigmoid, SShape, ZShape) the x at which the term
// reaches `degree`; for every other type, membership(shape, degree, inputs).
// `minimum` and `maximum` are the output variable's range.
double tsukamoto(const TermShape& shape, double degree, double minimum, double maximum,
                 std::span<const double> inputs = {}, std::span<const double> outputs = {}) noexcept;

// Whether fuzzylite treats the type as monotonic (Tsukamoto-capable).
bool is_monotonic(const TermShape& shape) noexcept;

}  // namespace fuzzynav::fuzzy
