// SPDX-License-Identifier: GPL-3.0-or-later
// Canonical rule text from a rule's structure, and the writers' choice of rule text.
#include <memory>
#include <vector>

#include "dsl/detail/numbers.hpp"
#include "dsl/detail/writers.hpp"
#include "dsl/rulebase.hpp"
#include "fuzzy_engine/names.hpp"

namespace fuzzynav::dsl {
namespace {
using fuzzy::AntecedentNode;

std::string proposition_text(const fuzzy::Proposition& p, const std::string& variable,
                             const std::vector<fuzzy::Term>& terms) {
  std::string text = variable + " is";
  for (fuzzy::Hedge h : p.hedges) text += " " + std::string(fuzzy::name_of(h));
  if (p.term != fuzzy::kNoTerm) {
    const auto index = static_cast<std::size_t>(p.term);
    text += " " + (index < terms.size() ? terms[index].name : std::string("?"));
  }
  return text;
}

// Precedence: or < and < proposition. Left-associative: a right operand of the same precedence
// needs parentheses ("a or (b or c)" is another program than "a or b or c").
struct Expression {
  int precedence = 3;
  std::string text;
};
}  // namespace

std::string format_rule(const fuzzy::Rule& rule, const fuzzy::EngineModel& model) {
  std::vector<Expression> stack;
  for (const AntecedentNode& node : rule.antecedent) {
    if (node.kind == AntecedentNode::Kind::Proposition) {
      const auto index = static_cast<std::size_t>(node.proposition);
      if (index >= rule.propositions.size()) return {};
      const fuzzy::Proposition& p = rule.propositions[index];
      const auto variable = static_cast<std::size_t>(p.variable);
      if (p.kind == fuzzy::VariableKind::Output) {
        if (variable >= model.outputs.size()) return {};
        stack.push_back(
            {3, proposition_text(p, model.outputs[variable].name, model.outputs[variable].terms)});
        continue;
      }
      if (variable >= model.inputs.size()) return {};
      stack.push_back({3, proposition_text(p, model.inputs[variable].name, model.inputs[variable].terms)});
      continue;
    }
    if (stack.size() < 2) return {};
    Expression right = std::move(stack.back());
    stack.pop_back();
    Expression left = std::move(stack.back());
    stack.pop_back();
    const int precedence = node.kind == AntecedentNode::Kind::And ? 2 : 1;
    if (left.precedence < precedence) left.text = "(" + left.text + ")";
    if (right.precedence <= precedence) right.text = "(" + right.text + ")";
    stack.push_back({precedence, left.text + (precedence == 2 ? " and " : " or ") + right.text});
  }
  if (stack.size() != 1) return {};
  std::string text = "if " + stack.front().text + " then ";
  for (std::size_t i = 0; i < rule.consequents.size(); ++i) {
    const fuzzy::Proposition& c = rule.consequents[i];
    const auto variable = static_cast<std::size_t>(c.variable);
    if (variable >= model.outputs.size()) return {};
    text +=
        (i ? " and " : "") + proposition_text(c, model.outputs[variable].name, model.outputs[variable].terms);
  }
  if (rule.weight != 1.0) text += " with " + detail::format_number(rule.weight);
  return text;
}

namespace detail {

bool same_rule_structure(const fuzzy::Rule& a, const fuzzy::Rule& b) {
  const auto same_proposition = [](const fuzzy::Proposition& x, const fuzzy::Proposition& y) {
    return x.kind == y.kind && x.variable == y.variable && x.term == y.term && x.hedges == y.hedges;
  };
  const auto same_list = [&](const std::vector<fuzzy::Proposition>& x,
                             const std::vector<fuzzy::Proposition>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!same_proposition(x[i], y[i])) return false;
    return true;
  };
  if (a.antecedent.size() != b.antecedent.size()) return false;
  for (std::size_t i = 0; i < a.antecedent.size(); ++i)
    if (a.antecedent[i].kind != b.antecedent[i].kind ||
        a.antecedent[i].proposition != b.antecedent[i].proposition)
      return false;
  return same_list(a.propositions, b.propositions) && same_list(a.consequents, b.consequents) &&
         a.weight == b.weight;
}

std::string rule_text_for_writing(const fuzzy::Rule& rule, const fuzzy::EngineModel& model) {
  if (!rule.text.empty() && rule.text.find_first_of("#\n\r") == std::string::npos) {
    const RuleResult parsed = parse_rule(rule.text, model);
    if (parsed.rule && same_rule_structure(*parsed.rule, rule)) return rule.text;
  }
  return format_rule(rule, model);
}

Diagnostic model_diagnostic(Severity severity, std::string message) {
  Diagnostic d;
  d.severity = severity;
  d.message = std::move(message);
  return d;
}

}  // namespace detail
}  // namespace fuzzynav::dsl
