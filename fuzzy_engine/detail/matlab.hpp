// SPDX-License-Identifier: GPL-3.0-or-later
// MATLAB/Octave semantics (EngineModel::semantics == Semantics::Matlab: a model read from a
// .fis file): what `evalfis` of Octave's fuzzy-logic-toolkit 0.4.6 computes. docs/engine.md
// lists the rules and the toolkit's quirks this reproduces. Private to fuzzy_engine/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy::detail {

struct CompiledEngine;

inline constexpr int kMatlabPoints = 101;  // evalfis's default num_points

struct MatlabProposition {
  std::int32_t input = 0;
  std::int32_t term = -1;  // -1: the constant `constant` (a disabled variable, `any`)
  double constant = 0.0;
  std::uint32_t hedge_begin = 0, hedge_count = 0;  // into CompiledEngine::hedges
};

struct MatlabRule {
  bool connect_or = false;  // the one operator joining the antecedent's propositions
  std::uint32_t proposition_begin = 0, proposition_count = 0;
};

struct MatlabData {
  std::vector<MatlabProposition> propositions;
  std::vector<MatlabRule> rules;  // parallel to CompiledEngine::rules
  // Per consequent on an integral (Mamdani) output: its term's membership, hedges applied,
  // at the output's points; offset into `rows`, or -1.
  std::vector<std::int64_t> consequent_row;
  std::vector<double> rows;
  std::vector<std::vector<double>> x;  // per output: linspace(min, max, 101)
  // Workspace layout.
  std::size_t reals_aggregated = 0;                    // [outputs][kMatlabPoints]
  std::size_t reals_locations = 0, reals_heights = 0;  // Sugeno: [outputs][capacity]
  std::size_t singleton_capacity = 0;
};

// The membership of x in `shape` by the toolkit's formula for the MF type the shape stands
// for (trimf, trapmf, gaussmf, gauss2mf, gbellmf, sigmf, dsigmf, psigmf, smf, zmf, pimf;
// `linear` and `constant` as a Mamdani output MF over `x_step`-spaced points); fuzzylite's
// formula for the types a .fis cannot express.
double matlab_membership(const TermShape& shape, double x, double x_step) noexcept;

// A hedge as the toolkit applies it to a membership degree (`not`: 1 - mu; `somewhat`,
// `very`, `extremely`: mu^0.5, mu^2, mu^3; the others as fuzzylite).
double matlab_hedge(Hedge hedge, double mu) noexcept;

// Fills `data` for `e` (compiled already); throws CompileError for what evalfis cannot mean.
void compile_matlab(CompiledEngine& e, MatlabData& data);

// One evaluation: writes outputs, rule degrees and fired flags like the fuzzylite path.
void evaluate_matlab(const CompiledEngine& e, double* reals, std::int32_t* ints,
                     std::span<const double> inputs, std::span<double> outputs) noexcept;

}  // namespace fuzzynav::fuzzy::detail
