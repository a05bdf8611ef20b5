// SPDX-License-Identifier: GPL-3.0-or-later
// Membership degrees of the term shapes, for the rulebase checks only (a term that lies outside
// its variable's range). The engine has its own, exact and fast, evaluator; these follow the
// same definitions (fuzzylite 6's documentation of each term class).
#pragma once

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::dsl::detail {

// The membership of `x` in `shape` (Constant: its value; Linear: not defined, returns NaN).
double membership(const fuzzy::TermShape& shape, double x);

// The largest membership of `shape` over [minimum, maximum], sampled densely and at the
// shape's own characteristic points (peaks, shoulders) that fall inside the interval.
double max_membership(const fuzzy::TermShape& shape, double minimum, double maximum);

// The height parameter of a shape (1 for shapes without one).
double height_of(const fuzzy::TermShape& shape);

}  // namespace fuzzynav::dsl::detail
