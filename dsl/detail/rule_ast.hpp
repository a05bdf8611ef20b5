// SPDX-License-Identifier: GPL-3.0-or-later
// The syntax tree of one rule: `if <antecedent> then <consequent> [with <weight>]`.
#pragma once

#include <boost/optional.hpp>
#include <boost/spirit/home/x3/support/ast/position_tagged.hpp>
#include <boost/spirit/home/x3/support/ast/variant.hpp>

#include <string>
#include <vector>

namespace fuzzynav::dsl::detail::rule_ast {
namespace x3 = boost::spirit::x3;

// A name, keyword or number as written.
struct Word : x3::position_tagged {
  std::string text;
};

// `variable is [hedge...] term`: `words` are the hedges and the term (or `any`), as written;
// which is which is decided by the compile pass, which knows the hedges and the terms.
struct Proposition : x3::position_tagged {
  Word variable;
  std::vector<Word> words;
};

struct Disjunction;

// A proposition or a parenthesized expression.
struct Operand : x3::variant<Proposition, x3::forward_ast<Disjunction>> {
  using base_type::base_type;
  using base_type::operator=;
};

// `and OPERAND` / `or CONJUNCTION`: the keyword is kept for its position.
struct AndOperand : x3::position_tagged {
  Word keyword;
  Operand operand;
};

// OPERAND (and OPERAND)*: `and` binds tighter than `or`; both are left-associative.
struct Conjunction : x3::position_tagged {
  Operand first;
  std::vector<AndOperand> rest;
};

struct OrOperand : x3::position_tagged {
  Word keyword;
  Conjunction operand;
};

struct Disjunction : x3::position_tagged {
  Conjunction first;
  std::vector<OrOperand> rest;
};

struct Rule : x3::position_tagged {
  Disjunction antecedent;
  std::vector<Proposition> consequents;
  boost::optional<Word> weight;
};

}  // namespace fuzzynav::dsl::detail::rule_ast
