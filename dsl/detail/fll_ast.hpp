// SPDX-License-Identifier: GPL-3.0-or-later
// The FLL syntax tree: one statement per line, as fuzzylite's FllImporter reads the language
// (`key: value` lines grouped into sections by `Engine:`, `InputVariable:`, `OutputVariable:`,
// `RuleBlock:`). Values stay text here; the compile pass (fll_reader.cpp, spec.cpp) interprets
// them, so it can name what it expected in the context it knows.
#pragma once

#include <boost/spirit/home/x3/support/ast/position_tagged.hpp>
#include <boost/spirit/home/x3/support/ast/variant.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace fuzzynav::dsl::detail::fll_ast {
namespace x3 = boost::spirit::x3;

// A run of non-blank characters (a name, a number, a keyword) as written.
struct Token : x3::position_tagged {
  std::string text;
};

// The rest of a line up to a comment, without surrounding blanks (a description, a name, a rule).
struct Text : x3::position_tagged {
  std::string text;
};

// A blank or comment-only line, or a line with a syntax error (already reported).
struct Nothing {};

enum class SectionKind : std::uint8_t { Engine, InputVariable, OutputVariable, RuleBlock };

struct SectionHeader : x3::position_tagged {
  SectionKind kind = SectionKind::Engine;
  Text name;
};

enum class Key : std::uint8_t {
  // text values
  Description,
  Rule,
  // two numbers
  Range,
  // booleans
  Enabled,
  LockRange,
  LockPrevious,
  LockValid,
  // operator names
  Aggregation,
  Accumulation,
  Conjunction,
  Disjunction,
  Implication,
  // a name and parameters
  Defuzzifier,
  Activation,
  Default,
};

// `description: TEXT`, `rule: TEXT`
struct TextProperty : x3::position_tagged {
  Key key = Key::Description;
  Text value;
};

// `term: NAME TYPE PARAMETERS...` (`values` are the type and the parameters)
struct TermProperty : x3::position_tagged {
  Token name;
  std::vector<Token> values;
};

// Every other known key: `range: 0 1`, `enabled: true`, `defuzzifier: Centroid 100`, ...
struct TokensProperty : x3::position_tagged {
  Key key = Key::Enabled;
  std::vector<Token> values;
};

// `word: ...` with a key the language does not know (reported with a suggestion).
struct UnknownProperty : x3::position_tagged {
  Token key;
  Text value;
};

// A line that is not `key: value` at all.
struct BadLine : x3::position_tagged {
  Text text;
};

// `#@key: value` on a line of its own: a fuzzynav extension fuzzylite reads as a comment
// (`#@semantics: matlab`, `#@properties: {...}`), see docs/rulebase-fll.md.
struct Directive : x3::position_tagged {
  Token key;
  Text value;
};

struct Statement : x3::variant<Nothing, Directive, SectionHeader, TextProperty, TermProperty, TokensProperty,
                               UnknownProperty, BadLine> {
  using base_type::base_type;
  using base_type::operator=;
};

using File = std::vector<Statement>;

}  // namespace fuzzynav::dsl::detail::fll_ast
