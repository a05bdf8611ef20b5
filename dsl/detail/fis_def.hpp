// SPDX-License-Identifier: GPL-3.0-or-later
// The .fis grammar, as MATLAB writes the format and Octave's fuzzy-logic-toolkit (readfis.m,
// version 0.4.6) reads it: `[Section]` headers, `Key=value` lines whose value is a quoted
// string, an array `[1 2 3]`, a membership function `'name':'type',[params]` or a bare number,
// and in [Rules] lines `in1 in2 ..., out1 ... (weight) : connective`. Lines starting with `#` or
// `%` are comments (as readfis skips them).
#pragma once

#include <boost/spirit/home/x3.hpp>
#include <boost/spirit/home/x3/support/utility/annotate_on_success.hpp>

#include "dsl/detail/config.hpp"
#include "dsl/detail/error_handler.hpp"
#include "dsl/detail/fis.hpp"
#include "dsl/detail/fis_ast.hpp"
#include "dsl/detail/fis_ast_adapted.hpp"

namespace fuzzynav::dsl::detail::fis_parser {
using x3::char_;
using x3::eoi;
using x3::eol;
using x3::lexeme;
using x3::lit;
using x3::raw;

struct set_text {
  template <typename Context>
  void operator()(const Context& context) const {
    const auto& range = x3::_attr(context);
    auto& node = x3::_val(context);
    Iterator begin = range.begin(), end = range.end();
    while (end != begin && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r')) --end;
    node.text.assign(begin, end);
    x3::get<x3::error_handler_tag>(context).get().tag(node, begin, end);
  }
};

struct array_class : x3::annotate_on_success {};
struct membership_class : x3::annotate_on_success {};
struct key_value_class : x3::annotate_on_success {};
struct rule_line_class : x3::annotate_on_success {};
struct statement_class : recover_at_next_line {};
struct file_class : report_and_fail {};

const x3::rule<class token_class, fis_ast::Token> array_item = "a number";
const x3::rule<class open_class, fis_ast::Token> open_bracket = "'['";
const x3::rule<class key_class, fis_ast::Token> key = "a key";
const x3::rule<class quoted_class, fis_ast::Quoted> quoted = "a quoted string";
const x3::rule<class raw_class, fis_ast::Raw> raw_value = "a value";
const x3::rule<class section_name_class, fis_ast::SectionName> section_name = "a section name";
const x3::rule<class bad_line_class, fis_ast::BadLine> bad_line = "a line";
const x3::rule<class rule_token_class, fis_ast::Token> rule_token = "a number";
const x3::rule<class weight_class, fis_ast::Token> rule_weight = "the rule weight";
const x3::rule<class connective_class, fis_ast::Token> rule_connective =
    "the connective (1 for and, 2 for or)";
const x3::rule<class indices_class, std::vector<fis_ast::Token>> consequent_indices =
    "the output indices after ','";
const x3::rule<array_class, fis_ast::Array> array = "an array [...]";
const x3::rule<membership_class, fis_ast::Membership> membership = "a membership function";
const x3::rule<class value_class, fis_ast::Value> value = "a value";
const x3::rule<key_value_class, fis_ast::KeyValue> key_value = "a 'Key=value' line";
const x3::rule<rule_line_class, fis_ast::RuleLine> rule_line = "a rule";
const x3::rule<class section_class, fis_ast::SectionName> section = "a section";
const x3::rule<class line_class, fis_ast::Statement> line = "a line";
const x3::rule<class end_of_line_class> end_of_line = "end of line";
const x3::rule<class close_bracket_class> close_bracket = "']'";
const x3::rule<statement_class, fis_ast::Statement> statement = "a line";
const file_type file = "a .fis file";

const auto array_item_def = lexeme[raw[+(char_ - char_(" \t\r\n,;[]"))]][set_text{}];
const auto open_bracket_def = lexeme[raw[lit('[')]][set_text{}];
const auto key_def = lexeme[raw[ascii_alpha >> *(ascii_alnum | char_('_'))]][set_text{}];
const auto quoted_def = lexeme[lit('\'') >> raw[*(char_ - char_("'\n"))][set_text{}] >> lit('\'')];
const auto raw_value_def = lexeme[raw[+(char_ - eol)]][set_text{}];
const auto section_name_def = lexeme[raw[*(char_ - char_("]\n"))]][set_text{}];
const auto bad_line_def = lexeme[raw[+(char_ - eol)]][set_text{}];
const auto rule_token_def = lexeme[raw[+(char_ - char_(" \t\r\n,():"))]][set_text{}];
const auto rule_weight_def = rule_token;
const auto rule_connective_def = rule_token;
const auto consequent_indices_def = +rule_token;
const auto close_bracket_def = lit(']');

const auto array_def = open_bracket > *(array_item >> -lit(',')) > close_bracket;
const auto membership_def = quoted >> ':' > quoted > ',' > array;
const auto value_def = membership | array | quoted | raw_value;
const auto key_value_def = key >> '=' > value;
const auto rule_line_def =
    +rule_token >> ',' > consequent_indices > '(' > rule_weight > ')' > ':' > rule_connective;
const auto section_def = lit('[') >> section_name > close_bracket;
const auto comment = x3::omit[x3::no_skip[*ascii_blank >> (lit('#') | lit('%')) >> *(char_ - eol)]];

const auto line_def = section | key_value | rule_line | bad_line | x3::attr(fis_ast::Nothing{});
const auto end_of_line_def = eol | eoi;
const auto statement_def = (comment >> x3::attr(fis_ast::Nothing{}) >> end_of_line) | (line > end_of_line);
const auto file_def = *(!eoi >> statement) > eoi;

BOOST_SPIRIT_DEFINE(array_item, open_bracket, key, quoted, raw_value, section_name, bad_line, rule_token,
                    rule_weight, rule_connective, consequent_indices, close_bracket, array, membership, value,
                    key_value, rule_line, section, line, end_of_line, statement, file)

}  // namespace fuzzynav::dsl::detail::fis_parser
