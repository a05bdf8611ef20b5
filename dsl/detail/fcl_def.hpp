// SPDX-License-Identifier: GPL-3.0-or-later
// The FCL grammar: IEC 61131-7's statement structure, as fuzzylite's FclImporter and
// jFuzzyLogic read it. Keywords are matched by the reader (case-insensitively); this grammar
// splits the file into statements and skips comments: `// ...`, `# ...` and `% ...` to the end
// of the line (fuzzylite), `(* ... *)` (IEC 61131-3) and `/* ... */` (jFuzzyLogic).
//
//   file      = (directive | statement)*
//   statement = keyword rest [";"]        rest: to the ";" or the end of the line
//             | "RULE" rule_rest [";"]    rule_rest: to the ";", across line breaks, or to
//                                         the start of the next statement
//   directive = "//@" key ":" text-to-end-of-line
#pragma once

#include <boost/spirit/home/x3.hpp>
#include <boost/spirit/home/x3/support/utility/annotate_on_success.hpp>

#include "dsl/detail/config.hpp"
#include "dsl/detail/error_handler.hpp"
#include "dsl/detail/fcl.hpp"
#include "dsl/detail/fcl_ast.hpp"
#include "dsl/detail/fcl_ast_adapted.hpp"

namespace fuzzynav::dsl::detail::fcl_parser {
using x3::char_;
using x3::eoi;
using x3::eol;
using x3::lexeme;
using x3::lit;
using x3::no_case;
using x3::raw;

struct set_text {
  template <typename Context>
  void operator()(const Context& context) const {
    const auto& range = x3::_attr(context);
    auto& node = x3::_val(context);
    Iterator begin = range.begin(), end = range.end();
    while (begin != end && (*begin == ' ' || *begin == '\t')) ++begin;
    while (end != begin && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r' || end[-1] == '\n')) --end;
    node.text.assign(begin, end);
    x3::get<x3::error_handler_tag>(context).get().tag(node, begin, end);
  }
};

struct statement_class : x3::annotate_on_success {};
struct directive_class : x3::annotate_on_success {};
struct item_class : recover_at_next_line {};
struct file_class : report_and_fail {};

const auto ident_char = ascii_alnum | char_('_');

const x3::rule<class keyword_class, fcl_ast::Word> keyword = "a keyword";
const x3::rule<class rule_keyword_class, fcl_ast::Word> rule_keyword = "'RULE'";
const x3::rule<class rest_class, fcl_ast::Text> rest = "the rest of the statement";
const x3::rule<class rule_rest_class, fcl_ast::Text> rule_rest = "a rule";
const x3::rule<class directive_key_class, fcl_ast::Word> directive_key = "a directive name";
const x3::rule<class directive_text_class, fcl_ast::Text> directive_text = "text";
const x3::rule<class bad_line_class, fcl_ast::BadLine> bad_line = "a line";
const x3::rule<statement_class, fcl_ast::Statement> statement = "a statement";
const x3::rule<class rule_statement_class, fcl_ast::Statement> rule_statement = "a rule";
const x3::rule<directive_class, fcl_ast::Directive> directive = "a directive";
const x3::rule<item_class, fcl_ast::Item> item = "a statement (a keyword such as FUZZIFY, TERM, RULE)";
const file_type file = "an FCL file";

// Where a statement starts on a line: a block keyword with its ':' or ':=' (AND : MIN), RULE,
// an END_ keyword, a directive. A rule's text goes on over a line break unless one follows.
const auto block_setting = no_case[lit("AND") | "OR" | "ACT" | "ACCU" | "ENABLED"] >> *ascii_blank >> ':';
const auto next_statement = *char_(" \t\r") >> (block_setting | no_case[lit("RULE") | "END_"] | lit("//@"));

const auto keyword_def = lexeme[raw[ascii_alpha >> *ident_char]][set_text{}];
const auto rule_keyword_def = lexeme[raw[no_case["RULE"] >> !ident_char]][set_text{}];
// (no_skip: the rest of a statement is on its own line; a skip would run into the next one.)
const auto rest_def = x3::no_skip[raw[*(char_ - char_(";\n"))]][set_text{}];
const auto rule_rest_def =
    x3::no_skip[raw[*((char_ - char_(";\n")) | (lit('\n') >> !next_statement))]][set_text{}];
const auto directive_key_def = lexeme[raw[+(ascii_alnum | char_("-_"))]][set_text{}];
const auto directive_text_def = x3::no_skip[raw[*(char_ - '\n')]][set_text{}];
const auto bad_line_def = lexeme[raw[+(char_ - '\n')]][set_text{}];

const auto statement_def = keyword >> rest >> -lit(';');
const auto rule_statement_def = rule_keyword >> rule_rest >> -lit(';');
const auto directive_def = x3::omit[lexeme[lit("//@")]] > directive_key > ':' > directive_text;
const auto item_def = directive | rule_statement | statement | bad_line;
const auto file_def = *(!eoi >> item) > eoi;

BOOST_SPIRIT_DEFINE(keyword, rule_keyword, rest, rule_rest, directive_key, directive_text, bad_line,
                    statement, rule_statement, directive, item, file)

}  // namespace fuzzynav::dsl::detail::fcl_parser
