// SPDX-License-Identifier: GPL-3.0-or-later
// One case per element of the rule language: propositions, hedges, `any`, and/or with
// fuzzylite's precedence and associativity, parentheses, consequents, weights; and parse_rule /
// format_rule on their own.
#include <catch2/catch.hpp>

#include <string>

#include "dsl/rulebase.hpp"
#include "fuzzy_engine/names.hpp"

namespace {
using namespace fuzzynav;
using fuzzy::AntecedentNode;
using fuzzy::Hedge;

fuzzy::EngineModel engine() {
  const std::string text =
      "InputVariable: a\n  range: 0 1\n  term: A1 Triangle 0 0 1\n  term: A2 Triangle 0 1 1\n"
      "InputVariable: b\n  range: 0 1\n  term: B1 Triangle 0 0 1\n  term: B2 Triangle 0 1 1\n"
      "InputVariable: c\n  range: 0 1\n  term: C1 Triangle 0 0 1\n"
      "OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n"
      "  term: Y1 Triangle 0 0 1\n  term: Y2 Triangle 0 1 1\n"
      "OutputVariable: z\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  term: Z1 "
      "Triangle 0 0 1\n"
      "RuleBlock: rb\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: Minimum\n"
      "  rule: if a is A1 then y is Y1\n";
  const auto result = dsl::parse_rulebase(text, dsl::Format::Fll, "engine.fll");
  REQUIRE(result.model);
  return *result.model;
}

fuzzy::Rule rule(const std::string& text) {
  const dsl::RuleResult result = dsl::parse_rule(text, engine(), "rule");
  INFO(dsl::format(result.diagnostics));
  REQUIRE(result.rule.has_value());
  return *result.rule;
}

// The antecedent as a postfix string over proposition texts, e.g. "a.A1 b.B1 and c.C1 or".
std::string postfix(const fuzzy::Rule& r) {
  const fuzzy::EngineModel m = engine();
  std::string out;
  for (const AntecedentNode& node : r.antecedent) {
    if (!out.empty()) out += " ";
    if (node.kind == AntecedentNode::Kind::And)
      out += "and";
    else if (node.kind == AntecedentNode::Kind::Or)
      out += "or";
    else {
      const fuzzy::Proposition& p = r.propositions.at(static_cast<std::size_t>(node.proposition));
      const auto& v = m.inputs.at(static_cast<std::size_t>(p.variable));
      out += v.name + ".";
      for (Hedge h : p.hedges) out += std::string(fuzzy::name_of(h)) + ".";
      out += p.term == fuzzy::kNoTerm ? std::string("-") : v.terms.at(static_cast<std::size_t>(p.term)).name;
    }
  }
  return out;
}

std::string first_error(const std::string& text) {
  const dsl::RuleResult result = dsl::parse_rule(text, engine(), "rule");
  for (const auto& d : result.diagnostics)
    if (d.severity == dsl::Severity::Error) return std::to_string(d.column) + ": " + d.message;
  return "";
}
}  // namespace

TEST_CASE("rules: a proposition resolves its variable and term to indices", "[rules]") {
  const fuzzy::Rule r = rule("if b is B2 then z is Z1");
  REQUIRE(r.propositions.size() == 1);
  CHECK(r.propositions[0].variable == 1);
  CHECK(r.propositions[0].term == 1);
  CHECK(r.propositions[0].hedges.empty());
  REQUIRE(r.consequents.size() == 1);
  CHECK(r.consequents[0].variable == 1);
  CHECK(r.consequents[0].term == 0);
  CHECK(r.weight == 1.0);
  CHECK(r.enabled);
  CHECK(r.text == "if b is B2 then z is Z1");
}

TEST_CASE("rules: 'and' binds tighter than 'or' (as in fuzzylite)", "[rules]") {
  CHECK(postfix(rule("if a is A1 or b is B1 and c is C1 then y is Y1")) == "a.A1 b.B1 c.C1 and or");
  CHECK(postfix(rule("if a is A1 and b is B1 or c is C1 then y is Y1")) == "a.A1 b.B1 and c.C1 or");
}

TEST_CASE("rules: 'and' and 'or' are left-associative (as in fuzzylite)", "[rules]") {
  CHECK(postfix(rule("if a is A1 or b is B1 or c is C1 then y is Y1")) == "a.A1 b.B1 or c.C1 or");
  CHECK(postfix(rule("if a is A1 and b is B1 and c is C1 then y is Y1")) == "a.A1 b.B1 and c.C1 and");
}

TEST_CASE("rules: parentheses override precedence and need no spaces", "[rules]") {
  CHECK(postfix(rule("if (a is A1 or b is B1) and c is C1 then y is Y1")) == "a.A1 b.B1 or c.C1 and");
  CHECK(postfix(rule("if a is A1 or (b is B1 or c is C1) then y is Y1")) == "a.A1 b.B1 c.C1 or or");
  CHECK(postfix(rule("if (a is A1)or(b is B1) then y is Y1")) == "a.A1 b.B1 or");
  CHECK(postfix(rule("if ((a is A1)) then y is Y1")) == "a.A1");
}

TEST_CASE("rules: hedges, in the order written (the one next to the term applies first)", "[rules]") {
  const fuzzy::Rule r = rule("if a is very not A1 then y is Y1");
  CHECK(r.propositions.at(0).hedges == std::vector<Hedge>{Hedge::Very, Hedge::Not});
  for (const auto& [name, hedge] : fuzzy::hedge_names()) {
    if (hedge == Hedge::Any) continue;
    CHECK(rule("if a is " + std::string(name) + " A1 then y is Y1").propositions.at(0).hedges ==
          std::vector<Hedge>{hedge});
  }
}

TEST_CASE("rules: 'x is any' has no term", "[rules]") {
  const fuzzy::Rule r = rule("if a is any and b is not any then y is Y1");
  CHECK(r.propositions.at(0).term == fuzzy::kNoTerm);
  CHECK(r.propositions.at(0).hedges == std::vector<Hedge>{Hedge::Any});
  CHECK(r.propositions.at(1).hedges == std::vector<Hedge>{Hedge::Not, Hedge::Any});
}

TEST_CASE("rules: consequents joined by 'and', with hedges (and a warning about them)", "[rules]") {
  const dsl::RuleResult result = dsl::parse_rule("if a is A1 then y is not Y2 and z is Z1", engine());
  REQUIRE(result.rule);
  REQUIRE(result.rule->consequents.size() == 2);
  CHECK(result.rule->consequents[0].hedges == std::vector<Hedge>{Hedge::Not});
  CHECK(result.rule->consequents[1].variable == 1);
  REQUIRE(result.diagnostics.size() == 1);
  CHECK(result.diagnostics[0].severity == dsl::Severity::Warning);
  CHECK(result.diagnostics[0].column == 22);  // at 'not'
}

TEST_CASE("rules: the weight after 'with', in fuzzylite's number syntax", "[rules]") {
  CHECK(rule("if a is A1 then y is Y1 with 0.5").weight == 0.5);
  CHECK(rule("if a is A1 then y is Y1 with .25").weight == 0.25);
  CHECK(rule("if a is A1 then y is Y1 with 1e-1").weight == 0.1);
}

TEST_CASE("rules: tabs and runs of blanks between words", "[rules]") {
  CHECK(postfix(rule("if\ta is  A1\tand   b is B1 then y is Y1")) == "a.A1 b.B1 and");
}

TEST_CASE("rules: parse_rule reports uses of 'and' and 'or'", "[rules]") {
  const auto both = dsl::parse_rule("if a is A1 and (b is B1 or c is C1) then y is Y1", engine());
  CHECK(both.uses_and);
  CHECK(both.uses_or);
  const auto neither = dsl::parse_rule("if a is A1 then y is Y1", engine());
  CHECK_FALSE(neither.uses_and);
  CHECK_FALSE(neither.uses_or);
}

TEST_CASE("rules: syntax errors name what was expected, at the right column", "[rules]") {
  CHECK(first_error("if a is A1 y is Y1") == "12: expected 'then', found 'y'");
  CHECK(first_error("if a is A1 then") ==
        "16: expected a proposition ('variable is term') after 'then', found end of rule");
  CHECK(first_error("if a A1 then y is Y1") == "6: expected 'is', found 'A1'");
  CHECK(first_error("if a is A1 and then y is Y1") ==
        "16: expected a proposition ('variable is term'), found 'then'");
  CHECK(first_error("if a is A1 then y is Y1 with") ==
        "29: expected a weight after 'with', found end of rule");
  CHECK(first_error("if a is A1 then y is Y1 extra") ==
        "25: unexpected 'extra' after the term 'Y1' (expected 'and', 'with' or the end of the rule)");
  CHECK(first_error("if a is A1 then y is Y1 with 0.5 extra") == "34: expected end of rule, found 'extra'");
  CHECK(first_error("if (a is A1 then y is Y1") == "4: unbalanced parentheses: '(' is never closed");
  CHECK(first_error("if a is A1) then y is Y1") == "11: unbalanced parentheses: ')' without a matching '('");
  CHECK(first_error("") == "1: empty rule: expected 'if ... then ...'");
}

TEST_CASE("rules: deeply nested parentheses are refused, not a stack overflow", "[rules]") {
  const std::string deep =
      "if " + std::string(10000, '(') + "a is A1" + std::string(10000, ')') + " then y is Y1";
  CHECK(first_error(deep).find("nested deeper than") != std::string::npos);
}

TEST_CASE("rules: format_rule prints the structure with the parentheses it needs", "[rules]") {
  const fuzzy::EngineModel m = engine();
  for (const std::string text :
       {"if a is A1 then y is Y1",
        "if a is very A1 and (b is B1 or c is C1) then y is Y1 and z is Z1 with 0.500",
        "if a is A1 or b is B1 and c is C1 then y is Y1", "if (a is A1 or b is B1) and c is C1 then y is Y1",
        "if a is A1 or (b is B1 or c is C1) then y is Y1",
        "if a is A1 and (b is B1 and c is C1) then y is Y1", "if a is any then y is not Y2"}) {
    const fuzzy::Rule r = rule(text);
    CHECK(dsl::format_rule(r, m) == text);
  }
  // Redundant parentheses go: the structure is the same.
  CHECK(dsl::format_rule(rule("if ((a is A1) and b is B1) then y is Y1"), m) ==
        "if a is A1 and b is B1 then y is Y1");
}
