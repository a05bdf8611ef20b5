// SPDX-License-Identifier: GPL-3.0-or-later
// Interval bounds of membership functions, hedges and norms, for the coverage analysis.
//
// Every function here is *sound*: for any x in the given interval the exact value lies inside
// the returned interval (widened outwards by a few ulps to absorb rounding). Bounds come from
// each term's monotone pieces: a term is monotone between its critical points (vertices,
// peaks, inflection ends, jumps), so its range over [lo, hi] is the hull of its values at lo,
// hi, the critical points inside and the one-sided limits at jumps. Products of monotone
// factors (PiShape, GaussianProduct, SigmoidProduct with unusual parameters) and
// SigmoidDifference use interval arithmetic on their factors, which is sound and tightens as
// the interval shrinks. A value that can be NaN (e.g. `somewhat` of a negative degree) makes
// the bound the whole real line.
//
// The point values are the engine's own (`fuzzy::membership`, and `fuzzy::hedge`, `tnorm`,
// `snorm` of operators.hpp), fuzzylite 6's semantics including its 1e-6 tolerance in case
// distinctions: a bound is sound for exactly what the engine computes, and there is one
// implementation of each membership function in the project.
#pragma once

#include <span>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy::interval {

struct Interval {
  double lo = 0.0;
  double hi = 0.0;

  static Interval point(double x) { return {x, x}; }
  static Interval everything();  // [-inf, +inf]: nothing is known
  bool contains(double x) const { return lo <= x && x <= hi; }
  double width() const { return hi - lo; }
  bool is_bounded() const;  // both ends finite
};

Interval hull(Interval a, Interval b);

// ---------------------------------------------------------------------------------------------
// Intervals. `inputs` bounds the engine's inputs, needed only by Linear terms.

Interval membership(const TermShape& shape, Interval x, std::span<const Interval> inputs = {});
Interval hedge(Hedge hedge, Interval degree);
Interval hedges(std::span<const Hedge> hedges, Interval degree);
Interval tnorm(TNorm norm, Interval a, Interval b);
Interval snorm(SNorm norm, Interval a, Interval b);
// weight * degree
Interval scale(double weight, Interval degree);

}  // namespace fuzzynav::fuzzy::interval
