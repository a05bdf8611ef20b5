// SPDX-License-Identifier: GPL-3.0-or-later
// The Function term's expression programs (fuzzy_engine/model.hpp, `Function`): what each step
// means, its name in fuzzylite's formula language and in C, and their evaluation.
//
// A program is postfix: operands push a value, an operator or function pops its arguments
// (the first argument deepest) and pushes its result. Every step has a C99 spelling, so an
// exporter prints a program as a C expression by walking it with a stack of strings
// (`c_spelling`: the operators that C lacks, fuzzylite's tolerant comparisons and logic, are
// small helper functions whose definitions `c_helper` gives).
//
// evaluate_function allocates nothing: its stack is a fixed array of kMaxFunctionStack values;
// check_function (called by fuzzy::compile) refuses a program that would need more.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy {

inline constexpr std::size_t kMaxFunctionStack = 64;  // values a program may hold at once
inline constexpr std::size_t kMaxFunctionSteps = 4096;

enum class FunctionStepKind : std::uint8_t { Operand, Operator, Function };

struct FunctionStepInfo {
  FunctionOp op;
  std::string_view name;  // fuzzylite's: "~", "+", "and", "sin", ... ("" for operands)
  FunctionStepKind kind;
  int arity;       // values popped (0 for operands)
  int precedence;  // operators: fuzzylite's (higher binds tighter); 0 otherwise
  bool right_associative;
  // C99: an operator token ("+", "-", "*", "/"; Negate is prefix "-") when c_operator, else a
  // function name (math.h's, or a helper named fl_*: see c_helper); "" for operands.
  std::string_view c_name;
  bool c_operator;
};

// Every step but the operands, in FunctionOp order, and one step's description.
std::span<const FunctionStepInfo> function_steps();
const FunctionStepInfo& info_of(FunctionOp op);
// The operator or function fuzzylite's formula language spells `name` ("^", "max", "and"), if any.
std::optional<FunctionOp> find_function_step(std::string_view name);

// The definition (C99) of a helper a C translation of a program calls (fl_not, fl_and, fl_or,
// fl_round, fl_gt, fl_ge, fl_eq, fl_neq, fl_le, fl_lt, fl_min, fl_max), for the ops that use
// one; empty for the others. They reproduce fuzzylite's 1e-6 tolerance and NaN handling.
std::string_view c_helper(FunctionOp op);
// The one definition every comparing helper relies on (fl_equal: fuzzylite's isEq), to print
// before them.
std::string_view function_c_prelude();

// The largest stack the program needs, or nullopt if it is malformed (an operator without
// enough operands, more than one value left, an empty program).
std::optional<std::size_t> function_stack_depth(std::span<const FunctionStep> program);

// Empty if `function` can be evaluated by an engine with `inputs` input and `outputs` output
// variables; else what is wrong (a malformed program, a stack deeper than kMaxFunctionStack,
// an index out of range, a non-finite number is allowed: fuzzylite reads `nan` and `inf`).
std::string check_function(const Function& function, std::size_t inputs, std::size_t outputs);

// The program's value at `x`, reading input values from `inputs` and output values from
// `outputs` (a missing one reads as NaN). A malformed program gives NaN. No allocation.
double evaluate_function(std::span<const FunctionStep> program, double x, std::span<const double> inputs,
                         std::span<const double> outputs) noexcept;

// Whether the program reads input or output variables (else it depends on x alone).
bool reads_variables(std::span<const FunctionStep> program) noexcept;
bool reads_outputs(std::span<const FunctionStep> program) noexcept;

}  // namespace fuzzynav::fuzzy
