// SPDX-License-Identifier: GPL-3.0-or-later
#include "dsl/detail/formula_compile.hpp"

#include <algorithm>
#include <cctype>

#include "dsl/detail/config.hpp"
#include "dsl/detail/formula.hpp"
#include "dsl/detail/numbers.hpp"
#include "dsl/rulebase.hpp"
#include "fuzzy_engine/function.hpp"

namespace fuzzynav::dsl::detail {
namespace {
using fuzzy::FunctionOp;

constexpr std::size_t kMaxNesting = 64;       // parentheses
constexpr std::size_t kMaxRightChains = 256;  // `^`, `~`, `!` (each a level of the grammar's recursion)

std::string suggestion(std::string_view name, const std::vector<std::string>& candidates) {
  const std::string near = closest_name(name, candidates);
  return near.empty() ? std::string() : "; did you mean '" + near + "'?";
}

// The nesting the recursive grammar would go through, checked before parsing so that a
// hostile formula cannot exhaust the stack.
bool check_nesting(std::string_view text, std::vector<RuleMessage>& messages) {
  std::vector<std::size_t> open;
  std::size_t chains = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '(') {
      open.push_back(i);
      if (open.size() > kMaxNesting) {
        messages.push_back({i, Severity::Error,
                            "parentheses nested deeper than " + std::to_string(kMaxNesting) + " levels"});
        return false;
      }
    } else if (c == ')') {
      if (open.empty()) {
        messages.push_back({i, Severity::Error, "unbalanced parentheses: ')' without a matching '('"});
        return false;
      }
      open.pop_back();
    } else if ((c == '^' || c == '~' || c == '!') && ++chains > kMaxRightChains) {
      messages.push_back(
          {i, Severity::Error,
           "more than " + std::to_string(kMaxRightChains) + " '^', '~' and '!' in one formula"});
      return false;
    }
  }
  if (!open.empty()) {
    messages.push_back({open.back(), Severity::Error, "unbalanced parentheses: '(' is never closed"});
    return false;
  }
  return true;
}

class Resolver {
 public:
  Resolver(std::string_view text, const ErrorHandler& positions, const fuzzy::EngineModel& model,
           const LateNameHint& hint, CompiledFormula& out)
      : text_(text), positions_(positions), model_(model), hint_(hint), out_(out) {}

  void expression(const formula_ast::Expression& node) {
    operand(node.first);
    for (const formula_ast::Tail& tail : node.rest) {
      operand(tail.operand);
      const auto op = fuzzy::find_function_step(tail.op.text);
      if (op) emit(*op);
    }
  }

  std::vector<fuzzy::FunctionStep> program;
  bool failed = false;

 private:
  void operand(const formula_ast::Operand& node) {
    struct Visitor {
      using result_type = void;
      Resolver& self;
      void operator()(const formula_ast::Word& w) const { self.word(w); }
      void operator()(const boost::spirit::x3::forward_ast<formula_ast::Call>& c) const {
        self.call(c.get());
      }
      void operator()(const boost::spirit::x3::forward_ast<formula_ast::Prefix>& p) const {
        self.operand(p.get().operand);
        if (const auto op = fuzzy::find_function_step(p.get().op.text)) self.emit(*op);
      }
      void operator()(const boost::spirit::x3::forward_ast<formula_ast::Expression>& e) const {
        self.expression(e.get());
      }
    };
    boost::apply_visitor(Visitor{*this}, node);
  }

  void call(const formula_ast::Call& node) {
    for (const formula_ast::Expression& argument : node.arguments) expression(argument);
    const std::string& name = node.name.text;
    const auto op = fuzzy::find_function_step(name);
    if (!op || fuzzy::info_of(*op).kind != fuzzy::FunctionStepKind::Function) {
      if (variable(name))
        error(node.name, "'" + name + "' is a variable, not a function");
      else
        error(node.name, "unknown function '" + name + "'" + suggestion(name, function_names()) + " (" +
                             list_functions() + ")");
      return;
    }
    const auto arity = static_cast<std::size_t>(fuzzy::info_of(*op).arity);
    if (node.arguments.size() != arity) {
      error(node.name, "function '" + name + "' takes " + std::to_string(arity) + " argument" +
                           (arity == 1 ? "" : "s") + ", found " + std::to_string(node.arguments.size()));
      return;
    }
    emit(*op);
  }

  void word(const formula_ast::Word& node) {
    const std::string& text = node.text;
    const ParsedNumber number = parse_number(text);
    if (number.error == NumberError::None) {
      program.push_back({FunctionOp::Number, 0, number.value});
      return;
    }
    if (number.error == NumberError::OutOfRange) {
      error(node, "number " + quote_token(text) + " is out of the range of a double");
      return;
    }
    if (text == "x") {
      program.push_back({FunctionOp::X, 0, 0.0});
      for (const auto& in : model_.inputs)
        if (in.name == "x")
          warning(node,
                  "'x' in a formula is the point at which the membership is taken, not input variable 'x' "
                  "(fuzzylite binds x last)");
      return;
    }
    for (std::size_t i = 0; i < model_.inputs.size(); ++i)
      if (model_.inputs[i].name == text) {
        program.push_back({FunctionOp::Input, static_cast<std::int32_t>(i), 0.0});
        return;
      }
    for (std::size_t i = 0; i < model_.outputs.size(); ++i)
      if (model_.outputs[i].name == text) {
        program.push_back({FunctionOp::Output, static_cast<std::int32_t>(i), 0.0});
        return;
      }
    if (const auto op = fuzzy::find_function_step(text);
        op && fuzzy::info_of(*op).kind == fuzzy::FunctionStepKind::Function) {
      error(node, "function '" + text + "' needs its arguments in parentheses: " + text + "(...)");
      return;
    }
    std::string message = "unknown variable '" + text + "' in the formula";
    // `1e-3`: fuzzylite's tokenizer splits at '-' and '+', leaving the word `1e`.
    const std::size_t end = positions_.end_of(node);
    const bool exponent_cut = !text.empty() && (text.back() == 'e' || text.back() == 'E') &&
                              std::isdigit(static_cast<unsigned char>(text.front())) && end < text_.size() &&
                              (text_[end] == '-' || text_[end] == '+');
    if (exponent_cut)
      message += " (fuzzylite splits a number at '-' and '+', so '" + text + text_[end] +
                 "...' is not one number: write it without an exponent sign, e.g. 0.001 for 1e-3)";
    else if (const std::string late = hint_ ? hint_(text) : std::string(); !late.empty()) {
      message += late;
    } else {
      std::vector<std::string> names{"x"};
      for (const auto& in : model_.inputs) names.push_back(in.name);
      for (const auto& o : model_.outputs) names.push_back(o.name);
      message += " (x, or a variable declared before this term)" + suggestion(text, names);
    }
    error(node, std::move(message));
  }

  bool variable(const std::string& name) const {
    for (const auto& in : model_.inputs)
      if (in.name == name) return true;
    for (const auto& o : model_.outputs)
      if (o.name == name) return true;
    return name == "x";
  }

  static std::vector<std::string> function_names() {
    std::vector<std::string> names;
    for (const auto& step : fuzzy::function_steps())
      if (step.kind == fuzzy::FunctionStepKind::Function) names.emplace_back(step.name);
    return names;
  }
  static std::string list_functions() {
    std::string out;
    for (const std::string& name : function_names()) out += (out.empty() ? "" : ", ") + name;
    return out;
  }

  void emit(FunctionOp op) { program.push_back({op, 0, 0.0}); }
  void error(const formula_ast::Word& word, std::string message) {
    failed = true;
    out_.messages.push_back({positions_.begin_of(word), Severity::Error, std::move(message)});
  }
  void warning(const formula_ast::Word& word, std::string message) {
    out_.messages.push_back({positions_.begin_of(word), Severity::Warning, std::move(message)});
  }

  std::string_view text_;
  const ErrorHandler& positions_;
  const fuzzy::EngineModel& model_;
  const LateNameHint& hint_;
  CompiledFormula& out_;
};

}  // namespace

CompiledFormula compile_formula(std::string_view text, const fuzzy::EngineModel& model,
                                const LateNameHint& hint) {
  CompiledFormula out;
  if (text.size() > kMaxRuleBytes) {
    out.messages.push_back({0, Severity::Error,
                            "formula is " + std::to_string(text.size()) +
                                " bytes long, more than the limit of " + std::to_string(kMaxRuleBytes)});
    return out;
  }
  if (is_blank(text)) {
    out.messages.push_back({0, Severity::Error, "empty formula: a Function term needs one, e.g. 'x^2'"});
    return out;
  }
  if (!check_nesting(text, out.messages)) return out;

  const Iterator begin = text.data(), end = text.data() + text.size();
  ErrorHandler handler(begin, end, "end of formula");
  formula_ast::Expression ast;
  Iterator iterator = begin;
  bool parsed = false;
  try {
    parsed =
        x3::phrase_parse(iterator, end, x3::with<x3::error_handler_tag>(std::ref(handler))[formula_grammar()],
                         formula_parser::skipper, ast);
  } catch (const x3::expectation_failure<Iterator>& failure) {
    handler.expected(failure.where(), failure.which());
  }
  if (!parsed) {
    if (handler.errors().empty()) {
      std::size_t first = 0;
      while (first < text.size() && std::isspace(static_cast<unsigned char>(text[first]))) ++first;
      handler.expected(begin + first, "an operand (a number, a variable, a function call or '(')");
    }
    const SyntaxError& e = handler.errors().front();
    std::string message = e.message;
    // The word before the error, for a function written without parentheses (`sin x`).
    std::size_t word_end = std::min(e.offset, text.size());
    while (word_end > 0 && std::isspace(static_cast<unsigned char>(text[word_end - 1]))) --word_end;
    std::size_t word_begin = word_end;
    while (word_begin > 0 &&
           std::string_view("(),!~^*/%+- \t\r\n").find(text[word_begin - 1]) == std::string_view::npos)
      --word_begin;
    const std::string before(text.substr(word_begin, word_end - word_begin));
    const auto function = fuzzy::find_function_step(before);
    if (e.offset < text.size() && text[e.offset] == '-')
      message += " (fuzzylite has no unary minus: negate with '~', e.g. ~x or 2 * ~3)";
    else if (function && fuzzy::info_of(*function).kind == fuzzy::FunctionStepKind::Function &&
             word_end < e.offset + 1)
      message += " ('" + before + "' is a function: write " + before + "(...))";
    out.messages.push_back({e.offset, Severity::Error, std::move(message)});
    return out;
  }
  Resolver resolver(text, handler, model, hint, out);
  resolver.expression(ast);
  if (resolver.failed) return out;
  const auto depth = fuzzy::function_stack_depth(resolver.program);
  if (!depth || *depth > fuzzy::kMaxFunctionStack || resolver.program.size() > fuzzy::kMaxFunctionSteps) {
    out.messages.push_back({0, Severity::Error,
                            "the formula is too large or too deeply nested (at most " +
                                std::to_string(fuzzy::kMaxFunctionStack) + " values pending at once)"});
    return out;
  }
  fuzzy::Function function;
  std::size_t first = 0, last = text.size();
  while (first < last && std::isspace(static_cast<unsigned char>(text[first]))) ++first;
  while (last > first && std::isspace(static_cast<unsigned char>(text[last - 1]))) --last;
  function.formula = std::string(text.substr(first, last - first));
  function.program = std::move(resolver.program);
  out.function = std::move(function);
  return out;
}

}  // namespace fuzzynav::dsl::detail
