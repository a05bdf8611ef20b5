// SPDX-License-Identifier: GPL-3.0-or-later
// The Function term's programs: each operator and function against fuzzylite's (fl::Function
// evaluating the same formula), the stack limit, malformed programs, and a Function term
// in an engine that reads inputs and outputs.
#include <catch2/catch.hpp>
#include <fl/Headers.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/function.hpp"
#include "fuzzy_engine/membership.hpp"

using namespace fuzzynav::fuzzy;

namespace {
FunctionStep number(double v) { return {FunctionOp::Number, 0, v}; }
FunctionStep x() { return {FunctionOp::X, 0, 0.0}; }
FunctionStep op(FunctionOp o) { return {o, 0, 0.0}; }

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }
}  // namespace

TEST_CASE("function: every step evaluates as fuzzylite's formula of the same name", "[function]") {
  // For each step: its formula in fuzzylite's language over x and a number, and our program.
  const std::vector<double> xs{-2.5,      -1.0, -0.5,     0.0,
                               1e-7,      0.3,  0.999999, 1.0,
                               1.0000004, 2.0,  7.25,     std::numeric_limits<double>::quiet_NaN()};
  int compared = 0;
  for (const FunctionStepInfo& info : function_steps()) {
    std::string formula;
    std::vector<FunctionStep> program;
    if (info.kind == FunctionStepKind::Operator && info.arity == 1) {
      formula = std::string(info.name) + "x";
      program = {x(), op(info.op)};
    } else if (info.kind == FunctionStepKind::Operator) {
      formula = "x " + std::string(info.name) + " 0.75";
      program = {x(), number(0.75), op(info.op)};
    } else if (info.arity == 1) {
      formula = std::string(info.name) + "(x)";
      program = {x(), op(info.op)};
    } else {
      formula = std::string(info.name) + "(x, 0.75)";
      program = {x(), number(0.75), op(info.op)};
    }
    INFO(formula);
    const std::unique_ptr<fl::Function> reference(fl::Function::create("f", formula, nullptr));
    for (double v : xs) {
      const double theirs = reference->membership(v);
      const double ours = evaluate_function(program, v, {}, {});
      INFO("x = " << v << ": ours " << ours << ", fuzzylite " << theirs);
      CHECK(same(ours, theirs));
      ++compared;
    }
  }
  CHECK(compared == static_cast<int>(function_steps().size() * xs.size()));
}

TEST_CASE("function: malformed programs and the stack limit", "[function]") {
  CHECK(function_stack_depth(std::vector<FunctionStep>{x(), number(2), op(FunctionOp::Add)}) == 2u);
  CHECK_FALSE(function_stack_depth(std::vector<FunctionStep>{x(), op(FunctionOp::Add)}));
  CHECK_FALSE(function_stack_depth(std::vector<FunctionStep>{x(), x()}));
  CHECK_FALSE(function_stack_depth(std::vector<FunctionStep>{}));
  CHECK(std::isnan(evaluate_function(std::vector<FunctionStep>{x(), op(FunctionOp::Add)}, 1.0, {}, {})));
  // A right-leaning chain x ^ (x ^ (x ^ ...)) holds every operand until the end.
  std::vector<FunctionStep> deep;
  for (std::size_t i = 0; i <= kMaxFunctionStack; ++i) deep.push_back(x());
  for (std::size_t i = 0; i < kMaxFunctionStack; ++i) deep.push_back(op(FunctionOp::Power));
  CHECK(function_stack_depth(deep) == kMaxFunctionStack + 1);
  CHECK_FALSE(check_function(Function{"deep", deep}, 0, 0).empty());
  CHECK(std::isnan(evaluate_function(deep, 1.0, {}, {})));  // refused at run time too, without overflow
  deep.erase(deep.begin());
  deep.pop_back();
  CHECK(check_function(Function{"deep", deep}, 0, 0).empty());
  CHECK(evaluate_function(deep, 1.0, {}, {}) == 1.0);
  CHECK_FALSE(check_function(Function{"in", {{FunctionOp::Input, 3, 0.0}}}, 2, 0).empty());
  CHECK_FALSE(check_function(Function{"out", {{FunctionOp::Output, 0, 0.0}}}, 2, 0).empty());
}

TEST_CASE("function: variables read inputs and outputs, a missing one is NaN", "[function]") {
  const std::vector<FunctionStep> program{{FunctionOp::Input, 1, 0.0},
                                          {FunctionOp::Output, 0, 0.0},
                                          op(FunctionOp::Multiply),
                                          x(),
                                          op(FunctionOp::Add)};
  const std::vector<double> inputs{0.0, 3.0}, outputs{0.5};
  CHECK(evaluate_function(program, 1.0, inputs, outputs) == 2.5);
  CHECK(std::isnan(evaluate_function(program, 1.0, inputs, {})));
  CHECK(reads_variables(program));
  CHECK(reads_outputs(program));
  CHECK_FALSE(reads_variables(std::vector<FunctionStep>{x()}));
  CHECK(membership(Function{"f", program}, 1.0, inputs, outputs) == 2.5);
}

TEST_CASE("function: every step has a C spelling, and the helpers it names are defined", "[function]") {
  for (const FunctionStepInfo& info : function_steps()) {
    INFO(info.name);
    CHECK_FALSE(info.c_name.empty());
    if (info.c_name.substr(0, 3) == "fl_")
      CHECK(c_helper(info.op).find(std::string(info.c_name) + "(") != std::string_view::npos);
  }
  CHECK(function_c_prelude().find("fl_equal") != std::string_view::npos);
}
