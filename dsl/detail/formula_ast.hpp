// SPDX-License-Identifier: GPL-3.0-or-later
// The syntax tree of a Function term's formula (fuzzylite's formula language): operands,
// prefix operators (`~`, `!`), binary operators by precedence level, function calls.
#pragma once

#include <boost/spirit/home/x3/support/ast/position_tagged.hpp>
#include <boost/spirit/home/x3/support/ast/variant.hpp>

#include <string>
#include <vector>

namespace fuzzynav::dsl::detail::formula_ast {
namespace x3 = boost::spirit::x3;

// A number or a name as written (what it is is decided when names are resolved), or an
// operator symbol.
struct Word : x3::position_tagged {
  std::string text;
};

struct Expression;
struct Prefix;
struct Call;

struct Operand
    : x3::variant<Word, x3::forward_ast<Call>, x3::forward_ast<Prefix>, x3::forward_ast<Expression>> {
  using base_type::base_type;
  using base_type::operator=;
};

// `~ operand`, `! operand`
struct Prefix : x3::position_tagged {
  Word op;
  Operand operand;
};

// `name(argument, ...)`
struct Call : x3::position_tagged {
  Word name;
  std::vector<Expression> arguments;
};

struct Tail : x3::position_tagged {
  Word op;
  Operand operand;
};

// `first op operand op operand ...` at one precedence level (left to right; `^` has at most
// one tail, whose operand holds the rest of the right-associative chain).
struct Expression : x3::position_tagged {
  Operand first;
  std::vector<Tail> rest;
};

}  // namespace fuzzynav::dsl::detail::formula_ast
