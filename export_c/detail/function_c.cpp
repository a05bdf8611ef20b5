// SPDX-License-Identifier: GPL-3.0-or-later
#include "export_c/detail/function_c.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <stdexcept>

#include "export_c/detail/c_code.hpp"
#include "fuzzy_engine/function.hpp"

namespace fuzzynav::export_c::detail {
namespace {

using fuzzy::FunctionOp;
using fuzzy::FunctionStep;

// A helper's C name in the generated file: fl_min -> PREFIX_fl_min (every file-scope name of a
// generated file carries its prefix, so several controllers compile as one translation unit).
std::string prefixed(std::string_view text, const std::string& prefix) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const bool word_start =
        i == 0 || !(std::isalnum(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '_');
    if (word_start && text.substr(i, 3) == "fl_") out += prefix + "_";
    out += text[i];
  }
  return out;
}

bool compares(FunctionOp op) {
  switch (op) {
    case FunctionOp::Not:
    case FunctionOp::And:
    case FunctionOp::Or:
    case FunctionOp::Gt:
    case FunctionOp::Ge:
    case FunctionOp::Eq:
    case FunctionOp::Neq:
    case FunctionOp::Le:
    case FunctionOp::Lt:
      return true;
    default:
      return false;
  }
}

struct Entry {
  std::string text;  // a C expression: a literal, a parameter or a temporary
  bool constant = false;
  double value = 0.0;  // when constant
};

}  // namespace

FunctionC function_c(const fuzzy::Function& function, const std::string& name, const std::string& comment,
                     const std::string& prefix, std::set<FunctionOp>& ops) {
  const Scalar exact{false};
  FunctionC result;
  bool reads_x = false;
  for (const FunctionStep& step : function.program) {
    if (step.op == FunctionOp::X) reads_x = true;
    if (step.op == FunctionOp::Input) result.inputs.push_back(step.index);
    if (step.op == FunctionOp::Output) result.outputs.push_back(step.index);
  }
  for (std::vector<int>* list : {&result.inputs, &result.outputs}) {
    std::sort(list->begin(), list->end());
    list->erase(std::unique(list->begin(), list->end()), list->end());
  }
  std::vector<std::string> lines;
  std::vector<Entry> stack;
  std::size_t temporaries = 0;
  for (const FunctionStep& step : function.program) {
    const fuzzy::FunctionStepInfo& info = fuzzy::info_of(step.op);
    switch (step.op) {
      case FunctionOp::Number:
        stack.push_back({exact.literal(step.value), true, step.value});
        continue;
      case FunctionOp::X:
        stack.push_back({"x", false, 0.0});
        continue;
      case FunctionOp::Input:
        stack.push_back({"i" + std::to_string(step.index), false, 0.0});
        continue;
      case FunctionOp::Output:
        stack.push_back({"o" + std::to_string(step.index), false, 0.0});
        continue;
      default:
        break;
    }
    const auto arity = static_cast<std::size_t>(info.arity);
    if (stack.size() < arity) throw std::logic_error("export_c: a malformed Function program");
    std::vector<Entry> args(stack.end() - static_cast<std::ptrdiff_t>(arity), stack.end());
    stack.resize(stack.size() - arity);
    if (std::all_of(args.begin(), args.end(), [](const Entry& e) { return e.constant; })) {
      // Folded by the engine's evaluator: the same operation, the same rounding.
      std::vector<FunctionStep> program;
      for (const Entry& e : args) program.push_back({FunctionOp::Number, 0, e.value});
      program.push_back({step.op, 0, 0.0});
      const double value = fuzzy::evaluate_function(program, 0.0, {}, {});
      stack.push_back({exact.literal(value), true, value});
      continue;
    }
    std::string expression;
    if (info.c_operator) {
      expression = arity == 1 ? std::string(info.c_name) + args[0].text
                              : args[0].text + " " + std::string(info.c_name) + " " + args[1].text;
    } else {
      std::string fn(info.c_name);
      if (fn.rfind("fl_", 0) == 0) {
        ops.insert(step.op);
        fn = prefix + "_" + fn;
      }
      expression = fn + "(" + args[0].text + (arity == 2 ? ", " + args[1].text : std::string()) + ")";
    }
    const std::string t = "t" + std::to_string(temporaries++);
    lines.push_back("  const double " + t + " = " + expression + ";");
    stack.push_back({t, false, 0.0});
  }
  if (stack.size() != 1) throw std::logic_error("export_c: a malformed Function program");

  std::string signature = "static double " + name + "(double x";
  for (int i : result.inputs) signature += ", double i" + std::to_string(i);
  for (int o : result.outputs) signature += ", double o" + std::to_string(o);
  signature += ")";
  std::string text = "/* " + comment_text(comment) + " */\n" + signature + "\n{\n";
  if (!reads_x) text += "  (void)x;\n";
  for (const std::string& line : lines) text += line + "\n";
  text += "  return " + stack.back().text + ";\n}\n";
  result.definition = text;
  return result;
}

std::string function_helpers(const std::set<FunctionOp>& ops, const std::string& prefix) {
  if (ops.empty()) return {};
  std::string text = "/* fuzzylite's Function operators (1e-6 comparisons, NaN-ignoring min and max). */\n";
  if (std::any_of(ops.begin(), ops.end(), compares)) text += prefixed(fuzzy::function_c_prelude(), prefix);
  for (FunctionOp op : ops) text += prefixed(fuzzy::c_helper(op), prefix);
  return text + "\n";
}

}  // namespace fuzzynav::export_c::detail
