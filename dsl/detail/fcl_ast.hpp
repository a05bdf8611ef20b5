// SPDX-License-Identifier: GPL-3.0-or-later
// The FCL (IEC 61131-7) syntax tree: a file is a sequence of statements `KEYWORD rest [;]`
// (`FUNCTION_BLOCK tipper`, `TERM poor := (0, 1) (4, 0)`, `METHOD : COG`, `RULE 1 : IF ...`)
// and fuzzynav directives (`//@resolution: 200`). Values stay text here, tagged with their
// position; the reader (fcl_reader.cpp) interprets them by block and keyword, so it can say
// what it expected where.
#pragma once

#include <boost/spirit/home/x3/support/ast/position_tagged.hpp>
#include <boost/spirit/home/x3/support/ast/variant.hpp>

#include <string>
#include <vector>

namespace fuzzynav::dsl::detail::fcl_ast {
namespace x3 = boost::spirit::x3;

struct Word : x3::position_tagged {
  std::string text;
};

// The rest of a statement, up to its `;` (or, without one, the end of its line; a RULE goes on
// over line breaks until its `;` or the next statement), blanks around it trimmed.
struct Text : x3::position_tagged {
  std::string text;
};

struct Statement : x3::position_tagged {
  Word keyword;
  Text rest;
};

// `//@key: value` on a line of its own: what FCL has no keyword for (fuzzylite reads it as a
// comment).
struct Directive : x3::position_tagged {
  Word key;
  Text value;
};

// A line that does not start with a keyword (reported by the reader).
struct BadLine : x3::position_tagged {
  std::string text;
};

struct Item : x3::variant<Statement, Directive, BadLine> {
  using base_type::base_type;
  using base_type::operator=;
};

using File = std::vector<Item>;

}  // namespace fuzzynav::dsl::detail::fcl_ast
