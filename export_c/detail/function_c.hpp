// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzylite's Function terms as C99: each term's postfix program (fuzzy_engine/function.hpp)
// written as one static function of straight-line statements, one temporary per step, with the
// steps over constants folded at export time (by the engine's own evaluate_function, so with the
// same rounding). The function takes x and exactly the variables the program reads, as doubles,
// and computes in double whatever the generated code's precision. Private to export_c/.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::export_c::detail {

struct FunctionC {
  std::string definition;    // `static double NAME(double x, double i<k>..., double o<k>...)`
  std::vector<int> inputs;   // the input variables it reads, in parameter order (ascending)
  std::vector<int> outputs;  // the output variables it reads, after the inputs (ascending)
};

// The C function of `function` named `name`. `ops` collects the steps that need a helper
// (function_helpers writes them); `prefix` is the generated file's name prefix.
FunctionC function_c(const fuzzy::Function& function, const std::string& name, const std::string& comment,
                     const std::string& prefix, std::set<fuzzy::FunctionOp>& ops);

// The definitions of the fl_* helpers `ops` call (fuzzylite's 1e-6 comparisons, NaN-ignoring
// min/max), named PREFIX_fl_*; empty when none.
std::string function_helpers(const std::set<fuzzy::FunctionOp>& ops, const std::string& prefix);

}  // namespace fuzzynav::export_c::detail
