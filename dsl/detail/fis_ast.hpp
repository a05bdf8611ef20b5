// SPDX-License-Identifier: GPL-3.0-or-later
// The syntax tree of a MATLAB/Octave .fis file: INI-like sections ([System], [Input1],
// [Output1], [Rules]) of `Key=value` lines, and rule lines of membership-function indices.
#pragma once

#include <boost/spirit/home/x3/support/ast/position_tagged.hpp>
#include <boost/spirit/home/x3/support/ast/variant.hpp>

#include <string>
#include <vector>

namespace fuzzynav::dsl::detail::fis_ast {
namespace x3 = boost::spirit::x3;

struct Token : x3::position_tagged {  // a run of characters without blanks or separators
  std::string text;
};
struct Quoted : x3::position_tagged {  // the text between single quotes
  std::string text;
};
struct Raw : x3::position_tagged {  // an unquoted value: the rest of the line
  std::string text;
};
struct SectionName : x3::position_tagged {  // the text between [ and ]
  std::string text;
};
struct BadLine : x3::position_tagged {
  std::string text;
};
struct Nothing {};  // blank, comment (# or %), or a line with a syntax error

// [p1 p2 ...]: `open` is the bracket, for positions.
struct Array : x3::position_tagged {
  Token open;
  std::vector<Token> items;
};

// 'name':'type',[parameters]
struct Membership : x3::position_tagged {
  Quoted name;
  Quoted type;
  Array parameters;
};

struct Value : x3::variant<Raw, Quoted, Array, Membership> {
  using base_type::base_type;
  using base_type::operator=;
};

struct KeyValue : x3::position_tagged {
  Token key;
  Value value;
};

// `1 -2 0, 3 (0.5) : 1`: antecedent indices, consequent indices, weight, connective.
struct RuleLine : x3::position_tagged {
  std::vector<Token> antecedent;
  std::vector<Token> consequent;
  Token weight;
  Token connective;
};

struct Statement : x3::variant<Nothing, SectionName, KeyValue, RuleLine, BadLine> {
  using base_type::base_type;
  using base_type::operator=;
};

using File = std::vector<Statement>;

}  // namespace fuzzynav::dsl::detail::fis_ast
