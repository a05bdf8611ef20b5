// SPDX-License-Identifier: GPL-3.0-or-later
#include "dsl/detail/rule_compile.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

#include "dsl/detail/config.hpp"
#include "dsl/detail/numbers.hpp"
#include "dsl/detail/rule.hpp"
#include "dsl/rulebase.hpp"
#include "fuzzy_engine/names.hpp"

namespace fuzzynav::dsl::detail {
namespace {
using fuzzy::AntecedentNode;

constexpr std::size_t kMaxNesting = 64;  // parentheses deeper than this are refused (stack depth)

bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.'; }

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string suggestion(std::string_view name, const std::vector<std::string>& candidates) {
  const std::string near = closest_name(name, candidates);
  return near.empty() ? std::string() : "; did you mean '" + near + "'?";
}

template <typename Variable>
std::vector<std::string> names_of(const std::vector<Variable>& items) {
  std::vector<std::string> names;
  for (const auto& item : items) names.push_back(item.name);
  return names;
}

template <typename Variable>
std::int32_t index_of(const std::vector<Variable>& items, std::string_view name) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<std::int32_t>(i);
  return -1;
}

std::vector<std::string> hedge_name_list() {
  std::vector<std::string> names;
  for (const auto& [text, value] : fuzzy::hedge_names()) names.emplace_back(text);
  return names;
}

// Checks the parentheses before parsing, so that an unbalanced one is named at its own position.
bool check_parentheses(std::string_view text, std::vector<RuleMessage>& messages) {
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '(') {
      open.push_back(i);
      if (open.size() > kMaxNesting) {
        messages.push_back({i, Severity::Error,
                            "parentheses nested deeper than " + std::to_string(kMaxNesting) + " levels"});
        return false;
      }
    } else if (text[i] == ')') {
      if (open.empty()) {
        messages.push_back({i, Severity::Error, "unbalanced parentheses: ')' without a matching '('"});
        return false;
      }
      open.pop_back();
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
  Resolver(const ErrorHandler& positions, const fuzzy::EngineModel& model, const LateNameHint& hint,
           CompiledRule& out)
      : positions_(positions), model_(model), hint_(hint), out_(out) {}

  void antecedent(const rule_ast::Disjunction& node, fuzzy::Rule& rule) {
    conjunction(node.first, rule);
    for (const rule_ast::OrOperand& next : node.rest) {
      if (out_.first_or == kNoOffset) out_.first_or = at(next.keyword);
      conjunction(next.operand, rule);
      rule.antecedent.push_back({AntecedentNode::Kind::Or, 0});
    }
  }

  void consequent(const rule_ast::Proposition& node, fuzzy::Rule& rule) {
    const std::string& name = node.variable.text;
    const std::int32_t index = index_of(model_.outputs, name);
    if (index < 0) {
      if (index_of(model_.inputs, name) >= 0)
        error(node.variable,
              "input variable '" + name + "' in a consequent: only output variables can be concluded");
      else
        error(node.variable, "unknown output variable '" + name + "'" +
                                 suggestion(name, names_of(model_.outputs)) + late(name));
      return;
    }
    fuzzy::Proposition proposition;
    proposition.variable = index;
    const auto& terms = model_.outputs[static_cast<std::size_t>(index)].terms;
    if (!hedges_and_term(node, terms, "output", proposition, /*consequent=*/true)) return;
    rule.consequents.push_back(std::move(proposition));
  }

 private:
  void conjunction(const rule_ast::Conjunction& node, fuzzy::Rule& rule) {
    operand(node.first, rule);
    for (const rule_ast::AndOperand& next : node.rest) {
      if (out_.first_and == kNoOffset) out_.first_and = at(next.keyword);
      operand(next.operand, rule);
      rule.antecedent.push_back({AntecedentNode::Kind::And, 0});
    }
  }

  void operand(const rule_ast::Operand& node, fuzzy::Rule& rule) {
    struct Visitor {
      using result_type = void;
      Resolver& self;
      fuzzy::Rule& rule;
      void operator()(const rule_ast::Proposition& p) const { self.antecedent_proposition(p, rule); }
      void operator()(const boost::spirit::x3::forward_ast<rule_ast::Disjunction>& d) const {
        self.antecedent(d.get(), rule);
      }
    };
    boost::apply_visitor(Visitor{*this, rule}, node);
  }

  void antecedent_proposition(const rule_ast::Proposition& node, fuzzy::Rule& rule) {
    // Keep the program well formed even when a name does not resolve (the rule is dropped then).
    rule.antecedent.push_back(
        {AntecedentNode::Kind::Proposition, static_cast<std::int32_t>(rule.propositions.size())});
    rule.propositions.emplace_back();
    const std::string& name = node.variable.text;
    const std::int32_t index = index_of(model_.inputs, name);
    fuzzy::Proposition& proposition = rule.propositions.back();
    if (index < 0) {
      // fuzzylite's chained inference: an output variable tested in an antecedent reads how far
      // the rules before have activated its term (docs/engine.md).
      if (const std::int32_t output = index_of(model_.outputs, name); output >= 0) {
        proposition.variable = output;
        proposition.kind = fuzzy::VariableKind::Output;
        hedges_and_term(node, model_.outputs[static_cast<std::size_t>(output)].terms, "output", proposition,
                        /*consequent=*/false);
        return;
      }
      std::vector<std::string> names = names_of(model_.inputs);
      for (const auto& out : model_.outputs) names.push_back(out.name);
      error(node.variable, "unknown variable '" + name + "'" + suggestion(name, names) + late(name));
      return;
    }
    proposition.variable = index;
    hedges_and_term(node, model_.inputs[static_cast<std::size_t>(index)].terms, "input", proposition,
                    /*consequent=*/false);
  }

  // words = hedge* (term | `any`)
  bool hedges_and_term(const rule_ast::Proposition& node, const std::vector<fuzzy::Term>& terms,
                       const char* kind, fuzzy::Proposition& proposition, bool consequent) {
    const std::vector<rule_ast::Word>& words = node.words;
    const std::string& variable = node.variable.text;
    const auto term_index = [&](const std::string& name) -> std::int32_t {
      for (std::size_t i = 0; i < terms.size(); ++i)
        if (terms[i].name == name) return static_cast<std::int32_t>(i);
      return -1;
    };
    const rule_ast::Word& last = words.back();
    for (std::size_t i = 0; i + 1 < words.size(); ++i) {
      const std::string& word = words[i].text;
      if (const auto hedge = fuzzy::find_name(fuzzy::hedge_names(), word)) {
        proposition.hedges.push_back(*hedge);
        continue;
      }
      if (term_index(word) >= 0) {
        error(words[i + 1],
              "unexpected '" + words[i + 1].text + "' after the term '" + word + "' (expected " +
                  (consequent ? "'and', 'with' or the end of the rule)" : "'and', 'or' or 'then')"));
      } else {
        error(words[i], "unknown hedge '" + word + "'" + suggestion(word, hedge_name_list()) +
                            " (hedges: not, very, somewhat, extremely, seldom, any)");
      }
      return false;
    }
    if (last.text == "any") {
      if (consequent) {
        error(last, "expected a term after 'any': a consequent concludes a term of '" + variable + "'");
        return false;
      }
      proposition.hedges.push_back(fuzzy::Hedge::Any);
      proposition.term = fuzzy::kNoTerm;
    } else if (fuzzy::find_name(fuzzy::hedge_names(), last.text)) {
      error_after(last, "expected a term after the hedge '" + last.text + "'");
      return false;
    } else {
      const std::int32_t index = term_index(last.text);
      if (index < 0) {
        std::vector<std::string> names;
        for (const auto& t : terms) names.push_back(t.name);
        error(last, "unknown term '" + last.text + "' of " + kind + " variable '" + variable + "'" +
                        suggestion(last.text, names));
        return false;
      }
      proposition.term = index;
    }
    // Under MATLAB semantics (a .fis model) a consequent NOT complements the output set, as expected.
    if (consequent && !proposition.hedges.empty() && model_.semantics == fuzzy::Semantics::Fuzzylite) {
      const std::string& hedge = words.front().text;
      if (hedge == "any")
        warning(words.front(),
                "hedge 'any' in a consequent sets the degree of '" + variable + " is " + last.text +
                    "' to 1 whatever the antecedent (fuzzylite applies consequent hedges to the "
                    "rule's activation degree)");
      else if (hedge == "not")
        warning(words.front(),
                "hedge 'not' in a consequent applies to the rule's activation degree, not to the "
                "term: at degree 0.1 fuzzylite activates " +
                    last.text +
                    " at 0.9; it does not "
                    "conclude the complement of " +
                    last.text + " (as MATLAB's NOT would)");
      else
        warning(words.front(), "hedge '" + hedge +
                                   "' in a consequent applies to the rule's activation degree, "
                                   "not to the term: fuzzylite activates " +
                                   last.text + " at " + hedge + "(degree); it does not conclude a '" + hedge +
                                   " " + last.text + "' set");
    }
    return true;
  }

  std::size_t at(const boost::spirit::x3::position_tagged& node) const { return positions_.begin_of(node); }
  void error(const rule_ast::Word& word, std::string message) {
    out_.messages.push_back({at(word), Severity::Error, std::move(message)});
  }
  void error_after(const rule_ast::Word& word, std::string message) {
    out_.messages.push_back({positions_.end_of(word), Severity::Error, std::move(message)});
  }
  void warning(const rule_ast::Word& word, std::string message) {
    out_.messages.push_back({at(word), Severity::Warning, std::move(message)});
  }
  std::string late(const std::string& name) const { return hint_ ? hint_(name) : std::string(); }

  const ErrorHandler& positions_;
  const fuzzy::EngineModel& model_;
  const LateNameHint& hint_;
  CompiledRule& out_;
};

// A keyword written in another case ("THEN") reads as a name, so the parser stumbles later:
// report the first such word at or before the error instead.
std::optional<RuleMessage> keyword_case_error(std::string_view text, std::size_t error_offset) {
  static constexpr std::array<std::string_view, 6> kKeywords{"if", "then", "is", "and", "or", "with"};
  for (std::size_t i = 0; i < text.size() && i <= error_offset;) {
    if (!is_name_char(text[i])) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && is_name_char(text[end])) ++end;
    const std::string_view word = text.substr(i, end - i);
    const std::string lowered = lower(word);
    if (word != lowered && std::find(kKeywords.begin(), kKeywords.end(), lowered) != kKeywords.end())
      return RuleMessage{
          i, Severity::Error,
          "expected '" + lowered + "', found '" + std::string(word) + "' (keywords are lower case)"};
    i = end;
  }
  return std::nullopt;
}
}  // namespace

bool is_reserved_word(std::string_view name) {
  static constexpr std::array<std::string_view, 6> kKeywords{"if", "then", "is", "and", "or", "with"};
  if (std::find(kKeywords.begin(), kKeywords.end(), name) != kKeywords.end()) return true;
  return fuzzy::find_name(fuzzy::hedge_names(), name).has_value();
}

bool is_valid_name(std::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), is_name_char) && !is_reserved_word(name);
}

CompiledRule compile_rule(std::string_view text, const fuzzy::EngineModel& model, const LateNameHint& hint) {
  CompiledRule out;
  if (text.size() > kMaxRuleBytes) {
    out.messages.push_back({0, Severity::Error,
                            "rule is " + std::to_string(text.size()) +
                                " bytes long, more than the limit of " + std::to_string(kMaxRuleBytes)});
    return out;
  }
  if (is_blank(text)) {
    out.messages.push_back({0, Severity::Error, "empty rule: expected 'if ... then ...'"});
    return out;
  }
  if (!check_parentheses(text, out.messages)) return out;

  const Iterator begin = text.data(), end = text.data() + text.size();
  ErrorHandler handler(begin, end, "end of rule");
  rule_ast::Rule ast;
  Iterator iterator = begin;
  bool parsed = false;
  try {
    parsed =
        x3::phrase_parse(iterator, end, x3::with<x3::error_handler_tag>(std::ref(handler))[rule_grammar()],
                         rule_parser::skipper, ast);
  } catch (const x3::expectation_failure<Iterator>& failure) {
    handler.expected(failure.where(), failure.which());
  }
  if (!parsed) {
    // The only failure without an expectation is a rule that does not start with `if`.
    if (handler.errors().empty()) {
      std::size_t first = 0;
      while (first < text.size() && std::isspace(static_cast<unsigned char>(text[first]))) ++first;
      handler.expected(begin + first, "'if'");
    }
    const SyntaxError& e = handler.errors().front();
    if (auto keyword = keyword_case_error(text, e.offset))
      out.messages.push_back(std::move(*keyword));
    else
      out.messages.push_back({e.offset, Severity::Error, e.message});
    return out;
  }

  fuzzy::Rule rule;
  std::size_t trimmed_begin = 0, trimmed_end = text.size();
  while (trimmed_begin < trimmed_end && std::isspace(static_cast<unsigned char>(text[trimmed_begin])))
    ++trimmed_begin;
  while (trimmed_end > trimmed_begin && std::isspace(static_cast<unsigned char>(text[trimmed_end - 1])))
    --trimmed_end;
  rule.text = std::string(text.substr(trimmed_begin, trimmed_end - trimmed_begin));

  Resolver resolver(handler, model, hint, out);
  resolver.antecedent(ast.antecedent, rule);
  for (const rule_ast::Proposition& p : ast.consequents) resolver.consequent(p, rule);

  if (ast.weight) {
    const rule_ast::Word& weight = *ast.weight;
    const ParsedNumber number = parse_number(weight.text);
    const std::size_t where = handler.begin_of(weight);
    if (number.error != NumberError::None) {
      out.messages.push_back(
          {where, Severity::Error, "weight " + quote_token(weight.text) + " is not a number"});
    } else if (!std::isfinite(number.value)) {
      out.messages.push_back(
          {where, Severity::Error, "weight must be a finite number, found " + quote_token(weight.text)});
    } else {
      rule.weight = number.value;
      if (number.value < 0.0 || number.value > 1.0)
        out.messages.push_back({where, Severity::Warning,
                                "weight " + weight.text +
                                    " is outside [0, 1] (fuzzylite accepts it and scales "
                                    "the activation degree by it)"});
    }
  }
  const bool failed = std::any_of(out.messages.begin(), out.messages.end(),
                                  [](const RuleMessage& m) { return m.severity == Severity::Error; });
  if (!failed) out.rule = std::move(rule);
  return out;
}

}  // namespace fuzzynav::dsl::detail
