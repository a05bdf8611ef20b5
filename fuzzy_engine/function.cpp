// SPDX-License-Identifier: GPL-3.0-or-later
// The Function term's programs: the step table (fuzzylite's names, precedences, C spellings)
// and the evaluator. The operators' and functions' semantics are fuzzylite 6's (its
// FunctionFactory and fl::Operation, documented in fl/Operation.h): `~` negates, `!` is 0 for a
// value within 1e-6 of 1 and 1 otherwise, `and`/`or` are 1 or 0 by the same test, `%` is fmod,
// comparisons (gt, ge, eq, neq, le, lt) use the 1e-6 tolerance, min/max ignore a NaN operand,
// round rounds half away from zero.
#include "fuzzy_engine/function.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "fuzzy_engine/fl_compare.hpp"

namespace fuzzynav::fuzzy {
namespace {
using K = FunctionStepKind;
using Op = FunctionOp;

constexpr std::size_t kFirstStep = static_cast<std::size_t>(Op::Negate);
constexpr std::size_t kStepCount = static_cast<std::size_t>(Op::Fmod) + 1 - kFirstStep;

constexpr std::array<FunctionStepInfo, kStepCount> kSteps{{
    {Op::Negate, "~", K::Operator, 1, 100, true, "-", true},
    {Op::Not, "!", K::Operator, 1, 100, true, "fl_not", false},
    {Op::Power, "^", K::Operator, 2, 90, true, "pow", false},
    {Op::Multiply, "*", K::Operator, 2, 80, false, "*", true},
    {Op::Divide, "/", K::Operator, 2, 80, false, "/", true},
    {Op::Modulo, "%", K::Operator, 2, 80, false, "fmod", false},
    {Op::Add, "+", K::Operator, 2, 70, false, "+", true},
    {Op::Subtract, "-", K::Operator, 2, 70, false, "-", true},
    {Op::And, "and", K::Operator, 2, 60, false, "fl_and", false},
    {Op::Or, "or", K::Operator, 2, 50, false, "fl_or", false},
    {Op::Acos, "acos", K::Function, 1, 0, false, "acos", false},
    {Op::Asin, "asin", K::Function, 1, 0, false, "asin", false},
    {Op::Atan, "atan", K::Function, 1, 0, false, "atan", false},
    {Op::Ceil, "ceil", K::Function, 1, 0, false, "ceil", false},
    {Op::Cos, "cos", K::Function, 1, 0, false, "cos", false},
    {Op::Cosh, "cosh", K::Function, 1, 0, false, "cosh", false},
    {Op::Exp, "exp", K::Function, 1, 0, false, "exp", false},
    {Op::Abs, "abs", K::Function, 1, 0, false, "fabs", false},
    {Op::Fabs, "fabs", K::Function, 1, 0, false, "fabs", false},
    {Op::Floor, "floor", K::Function, 1, 0, false, "floor", false},
    {Op::Log, "log", K::Function, 1, 0, false, "log", false},
    {Op::Log10, "log10", K::Function, 1, 0, false, "log10", false},
    {Op::Round, "round", K::Function, 1, 0, false, "fl_round", false},
    {Op::Sin, "sin", K::Function, 1, 0, false, "sin", false},
    {Op::Sinh, "sinh", K::Function, 1, 0, false, "sinh", false},
    {Op::Sqrt, "sqrt", K::Function, 1, 0, false, "sqrt", false},
    {Op::Tan, "tan", K::Function, 1, 0, false, "tan", false},
    {Op::Tanh, "tanh", K::Function, 1, 0, false, "tanh", false},
    {Op::Log1p, "log1p", K::Function, 1, 0, false, "log1p", false},
    {Op::Acosh, "acosh", K::Function, 1, 0, false, "acosh", false},
    {Op::Asinh, "asinh", K::Function, 1, 0, false, "asinh", false},
    {Op::Atanh, "atanh", K::Function, 1, 0, false, "atanh", false},
    {Op::Gt, "gt", K::Function, 2, 0, false, "fl_gt", false},
    {Op::Ge, "ge", K::Function, 2, 0, false, "fl_ge", false},
    {Op::Eq, "eq", K::Function, 2, 0, false, "fl_eq", false},
    {Op::Neq, "neq", K::Function, 2, 0, false, "fl_neq", false},
    {Op::Le, "le", K::Function, 2, 0, false, "fl_le", false},
    {Op::Lt, "lt", K::Function, 2, 0, false, "fl_lt", false},
    {Op::Min, "min", K::Function, 2, 0, false, "fl_min", false},
    {Op::Max, "max", K::Function, 2, 0, false, "fl_max", false},
    {Op::Pow, "pow", K::Function, 2, 0, false, "pow", false},
    {Op::Atan2, "atan2", K::Function, 2, 0, false, "atan2", false},
    {Op::Fmod, "fmod", K::Function, 2, 0, false, "fmod", false},
}};

constexpr bool table_in_order() {
  for (std::size_t i = 0; i < kSteps.size(); ++i)
    if (static_cast<std::size_t>(kSteps[i].op) != kFirstStep + i) return false;
  return true;
}
static_assert(table_in_order(), "kSteps must list the FunctionOp steps in declaration order");

constexpr FunctionStepInfo kOperandInfo{Op::Number, "", K::Operand, 0, 0, false, "", false};

constexpr std::string_view kEqualWithin =
    "static int fl_equal(double a, double b) {\n"
    "  return a == b || fabs(a - b) < 1e-6 || (a != a && b != b);\n"
    "}\n";

double truth(bool b) noexcept { return b ? 1.0 : 0.0; }

double round_half_away(double x) noexcept { return x > 0.0 ? std::floor(x + 0.5) : std::ceil(x - 0.5); }

}  // namespace

std::span<const FunctionStepInfo> function_steps() { return kSteps; }

const FunctionStepInfo& info_of(FunctionOp op) {
  const auto i = static_cast<std::size_t>(op);
  return i < kFirstStep ? kOperandInfo : kSteps[i - kFirstStep];
}

std::optional<FunctionOp> find_function_step(std::string_view name) {
  for (const FunctionStepInfo& info : kSteps)
    if (info.name == name) return info.op;
  return std::nullopt;
}

std::string_view c_helper(FunctionOp op) {
  // Each helper that compares with fuzzylite's tolerance relies on fl_equal (printed with it).
  switch (op) {
    case Op::Not:
      return "static double fl_not(double a) { return fl_equal(a, 1.0) ? 0.0 : 1.0; }\n";
    case Op::And:
      return "static double fl_and(double a, double b) { return fl_equal(a, 1.0) && fl_equal(b, 1.0); }\n";
    case Op::Or:
      return "static double fl_or(double a, double b) { return fl_equal(a, 1.0) || fl_equal(b, 1.0); }\n";
    case Op::Round:
      return "static double fl_round(double x) { return x > 0.0 ? floor(x + 0.5) : ceil(x - 0.5); }\n";
    case Op::Gt:
      return "static double fl_gt(double a, double b) { return !fl_equal(a, b) && a > b; }\n";
    case Op::Ge:
      return "static double fl_ge(double a, double b) { return fl_equal(a, b) || a > b; }\n";
    case Op::Eq:
      return "static double fl_eq(double a, double b) { return fl_equal(a, b); }\n";
    case Op::Neq:
      return "static double fl_neq(double a, double b) { return !fl_equal(a, b); }\n";
    case Op::Le:
      return "static double fl_le(double a, double b) { return fl_equal(a, b) || a < b; }\n";
    case Op::Lt:
      return "static double fl_lt(double a, double b) { return !fl_equal(a, b) && a < b; }\n";
    case Op::Min:
      return "static double fl_min(double a, double b) { return a != a ? b : b != b ? a : a < b ? a : b; }\n";
    case Op::Max:
      return "static double fl_max(double a, double b) { return a != a ? b : b != b ? a : a > b ? a : b; }\n";
    default:
      return {};
  }
}

std::optional<std::size_t> function_stack_depth(std::span<const FunctionStep> program) {
  std::size_t depth = 0, deepest = 0;
  for (const FunctionStep& step : program) {
    const auto arity = static_cast<std::size_t>(info_of(step.op).arity);
    if (static_cast<std::size_t>(step.op) >= static_cast<std::size_t>(Op::Fmod) + 1) return std::nullopt;
    if (depth < arity) return std::nullopt;
    depth = depth - arity + 1;
    deepest = std::max(deepest, depth);
  }
  if (depth != 1) return std::nullopt;
  return deepest;
}

std::string check_function(const Function& function, std::size_t inputs, std::size_t outputs) {
  if (function.program.size() > kMaxFunctionSteps)
    return "the formula has " + std::to_string(function.program.size()) + " steps, more than the limit of " +
           std::to_string(kMaxFunctionSteps);
  const auto depth = function_stack_depth(function.program);
  if (!depth) return "malformed formula program (an operator lacks operands, or values are left over)";
  if (*depth > kMaxFunctionStack)
    return "the formula needs " + std::to_string(*depth) + " values at once, more than the limit of " +
           std::to_string(kMaxFunctionStack) + " (nest it less deeply)";
  for (const FunctionStep& step : function.program) {
    if (step.op == Op::Input && (step.index < 0 || static_cast<std::size_t>(step.index) >= inputs))
      return "the formula refers to input variable #" + std::to_string(step.index) + ", but the engine has " +
             std::to_string(inputs);
    if (step.op == Op::Output && (step.index < 0 || static_cast<std::size_t>(step.index) >= outputs))
      return "the formula refers to output variable #" + std::to_string(step.index) +
             ", but the engine has " + std::to_string(outputs);
  }
  return {};
}

bool reads_variables(std::span<const FunctionStep> program) noexcept {
  for (const FunctionStep& step : program)
    if (step.op == Op::Input || step.op == Op::Output) return true;
  return false;
}

bool reads_outputs(std::span<const FunctionStep> program) noexcept {
  for (const FunctionStep& step : program)
    if (step.op == Op::Output) return true;
  return false;
}

double evaluate_function(std::span<const FunctionStep> program, double x, std::span<const double> inputs,
                         std::span<const double> outputs) noexcept {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double stack[kMaxFunctionStack];
  std::size_t top = 0;  // values on the stack
  for (const FunctionStep& step : program) {
    const int arity = info_of(step.op).arity;
    if (top < static_cast<std::size_t>(arity) || (arity == 0 && top == kMaxFunctionStack)) return kNaN;
    const double b = arity >= 1 ? stack[top - 1] : 0.0;  // the last argument
    const double a = arity == 2 ? stack[top - 2] : 0.0;  // the first of two
    double& out = arity == 0 ? stack[top] : stack[top - static_cast<std::size_t>(arity)];
    switch (step.op) {
      case Op::Number:
        out = step.value;
        break;
      case Op::X:
        out = x;
        break;
      case Op::Input:
        out = step.index >= 0 && static_cast<std::size_t>(step.index) < inputs.size()
                  ? inputs[static_cast<std::size_t>(step.index)]
                  : kNaN;
        break;
      case Op::Output:
        out = step.index >= 0 && static_cast<std::size_t>(step.index) < outputs.size()
                  ? outputs[static_cast<std::size_t>(step.index)]
                  : kNaN;
        break;
      case Op::Negate:
        out = -b;
        break;
      case Op::Not:
        out = detail::fl_eq(b, 1.0) ? 0.0 : 1.0;
        break;
      case Op::Power:
      case Op::Pow:
        out = std::pow(a, b);
        break;
      case Op::Multiply:
        out = a * b;
        break;
      case Op::Divide:
        out = a / b;
        break;
      case Op::Modulo:
      case Op::Fmod:
        out = std::fmod(a, b);
        break;
      case Op::Add:
        out = a + b;
        break;
      case Op::Subtract:
        out = a - b;
        break;
      case Op::And:
        out = truth(detail::fl_eq(a, 1.0) && detail::fl_eq(b, 1.0));
        break;
      case Op::Or:
        out = truth(detail::fl_eq(a, 1.0) || detail::fl_eq(b, 1.0));
        break;
      case Op::Acos:
        out = std::acos(b);
        break;
      case Op::Asin:
        out = std::asin(b);
        break;
      case Op::Atan:
        out = std::atan(b);
        break;
      case Op::Ceil:
        out = std::ceil(b);
        break;
      case Op::Cos:
        out = std::cos(b);
        break;
      case Op::Cosh:
        out = std::cosh(b);
        break;
      case Op::Exp:
        out = std::exp(b);
        break;
      case Op::Abs:
      case Op::Fabs:
        out = std::fabs(b);
        break;
      case Op::Floor:
        out = std::floor(b);
        break;
      case Op::Log:
        out = std::log(b);
        break;
      case Op::Log10:
        out = std::log10(b);
        break;
      case Op::Round:
        out = round_half_away(b);
        break;
      case Op::Sin:
        out = std::sin(b);
        break;
      case Op::Sinh:
        out = std::sinh(b);
        break;
      case Op::Sqrt:
        out = std::sqrt(b);
        break;
      case Op::Tan:
        out = std::tan(b);
        break;
      case Op::Tanh:
        out = std::tanh(b);
        break;
      case Op::Log1p:
        out = std::log1p(b);
        break;
      case Op::Acosh:
        out = std::acosh(b);
        break;
      case Op::Asinh:
        out = std::asinh(b);
        break;
      case Op::Atanh:
        out = std::atanh(b);
        break;
      case Op::Gt:
        out = truth(detail::fl_gt(a, b));
        break;
      case Op::Ge:
        out = truth(detail::fl_ge(a, b));
        break;
      case Op::Eq:
        out = truth(detail::fl_eq(a, b));
        break;
      case Op::Neq:
        out = truth(!detail::fl_eq(a, b));
        break;
      case Op::Le:
        out = truth(detail::fl_le(a, b));
        break;
      case Op::Lt:
        out = truth(detail::fl_lt(a, b));
        break;
      case Op::Min:
        out = detail::is_nan(a) ? b : detail::is_nan(b) ? a : (a < b ? a : b);
        break;
      case Op::Max:
        out = detail::is_nan(a) ? b : detail::is_nan(b) ? a : (a > b ? a : b);
        break;
      case Op::Atan2:
        out = std::atan2(a, b);
        break;
      default:
        return kNaN;
    }
    top = top - static_cast<std::size_t>(arity) + 1;
  }
  return top == 1 ? stack[0] : kNaN;
}

std::string_view function_c_prelude() { return kEqualWithin; }

}  // namespace fuzzynav::fuzzy
