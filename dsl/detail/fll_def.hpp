// SPDX-License-Identifier: GPL-3.0-or-later
// The FLL structure grammar: a file is a list of lines, each a section header, a `key: value`
// property, a fuzzynav directive, or nothing (blank or comment). Keywords are case-sensitive,
// as in fuzzylite. Values are split into tokens; their meaning is the compile pass's business.
#pragma once

#include <boost/spirit/home/x3.hpp>
#include <boost/spirit/home/x3/support/utility/annotate_on_success.hpp>

#include "dsl/detail/config.hpp"
#include "dsl/detail/error_handler.hpp"
#include "dsl/detail/fll.hpp"
#include "dsl/detail/fll_ast.hpp"
#include "dsl/detail/fll_ast_adapted.hpp"

namespace fuzzynav::dsl::detail::fll_parser {
using fll_ast::Key;
using fll_ast::SectionKind;
using x3::char_;
using x3::eoi;
using x3::eol;
using x3::lexeme;
using x3::lit;
using x3::raw;

// ---- keyword tables ---------------------------------------------------------------------------
struct section_keyword_table : x3::symbols<SectionKind> {
  section_keyword_table() {
    add("Engine", SectionKind::Engine)("InputVariable", SectionKind::InputVariable)(
        "OutputVariable", SectionKind::OutputVariable)("RuleBlock", SectionKind::RuleBlock);
  }
};
struct text_key_table : x3::symbols<Key> {
  text_key_table() { add("description", Key::Description)("rule", Key::Rule); }
};
struct tokens_key_table : x3::symbols<Key> {
  tokens_key_table() {
    add("range", Key::Range)("enabled", Key::Enabled)("lock-range", Key::LockRange)(
        "lock-previous", Key::LockPrevious)("lock-valid", Key::LockValid)("aggregation", Key::Aggregation)(
        "accumulation", Key::Accumulation)("conjunction", Key::Conjunction)("disjunction", Key::Disjunction)(
        "implication", Key::Implication)("defuzzifier", Key::Defuzzifier)("activation", Key::Activation)(
        "default", Key::Default);
  }
};
const section_keyword_table section_keywords;
const text_key_table text_keys;
const tokens_key_table tokens_keys;

// Characters of a key or name (fuzzylite keeps [A-Za-z0-9_.] in names; keys also have '-').
const auto key_char = ascii_alnum | char_("-_.");

// ---- leaf nodes: the text of a raw range, tagged with its position ----------------------------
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
struct set_bad_line {
  template <typename Context>
  void operator()(const Context& context) const {
    x3::_val(context).text = x3::_attr(context);
  }
};

// ---- rule ids: composite nodes are tagged on success; a statement recovers at the next line --
struct section_header_class : x3::annotate_on_success {};
struct text_property_class : x3::annotate_on_success {};
struct term_property_class : x3::annotate_on_success {};
struct tokens_property_class : x3::annotate_on_success {};
struct unknown_property_class : x3::annotate_on_success {};
struct directive_class : x3::annotate_on_success {};
struct statement_class : recover_at_next_line {};
struct file_class : report_and_fail {};

// ---- rules (the names are what a syntax error says was expected) ------------------------------
const x3::rule<class token_class, fll_ast::Token> token = "a value";
const x3::rule<class key_class, fll_ast::Token> key = "a key";
const x3::rule<class term_name_class, fll_ast::Token> term_name = "a term name";
const x3::rule<class text_class, fll_ast::Text> text = "text";
const x3::rule<class nonempty_text_class, fll_ast::Text> nonempty_text = "text";
const x3::rule<class directive_text_class, fll_ast::Text> directive_text = "text";

const x3::rule<section_header_class, fll_ast::SectionHeader> section_header = "a section header";
const x3::rule<text_property_class, fll_ast::TextProperty> text_property = "a property";
const x3::rule<term_property_class, fll_ast::TermProperty> term_property = "a term";
const x3::rule<tokens_property_class, fll_ast::TokensProperty> tokens_property = "a property";
const x3::rule<unknown_property_class, fll_ast::UnknownProperty> unknown_property = "a property";
const x3::rule<class bad_line_class, fll_ast::BadLine> bad_line = "a line";
const x3::rule<directive_class, fll_ast::Directive> directive = "a directive";
const x3::rule<class line_class, fll_ast::Statement> line = "a statement";
const x3::rule<class end_of_line_class> end_of_line = "end of line";
const x3::rule<statement_class, fll_ast::Statement> statement = "a statement";
const file_type file = "an FLL file";

const auto token_def = lexeme[raw[+(char_ - char_(" \t\r\n#"))]][set_text{}];
const auto key_def = lexeme[raw[+key_char]][set_text{}];
const auto term_name_def = token;
const auto text_def = lexeme[raw[*(char_ - char_("\n#"))]][set_text{}];
const auto nonempty_text_def = lexeme[raw[+(char_ - char_("\n#"))]][set_text{}];
const auto directive_text_def = lexeme[raw[*(char_ - '\n')]][set_text{}];

// `Engine: NAME`, `InputVariable: NAME`, ...
const auto section_header_def = lexeme[section_keywords >> !key_char] >> ':' > text;
// `description: TEXT`, `rule: TEXT`
const auto text_property_def = lexeme[text_keys >> !key_char] >> ':' > text;
// `term: NAME TYPE PARAMETER...`
const auto term_property_def = lexeme[lit("term") >> !key_char] >> ':' > term_name > *token;
// `range: 0 1`, `enabled: true`, `defuzzifier: Centroid 100`, `activation: Threshold >= 0.1`, ...
// (value counts are checked by the reader, which knows what each key takes)
const auto tokens_property_def = lexeme[tokens_keys >> !key_char] >> ':' > *token;
// `whatever: ...`
const auto unknown_property_def = key >> ':' > text;
const auto bad_line_def = nonempty_text[set_bad_line{}];
// `#@key: value` alone on its line (not skipped as a comment: no pre-skip before `#@`)
const auto directive_def =
    x3::omit[x3::no_skip[*ascii_blank >> lit("#@") >> &(+key_char >> *ascii_blank >> ':')]] > key > ':' >
    directive_text;

const auto line_def = section_header | text_property | term_property | tokens_property | unknown_property |
                      bad_line | x3::attr(fll_ast::Nothing{});
const auto end_of_line_def = eol | eoi;
const auto statement_def = directive | (line > end_of_line);
const auto file_def = *(!eoi >> statement) > eoi;

BOOST_SPIRIT_DEFINE(token, key, term_name, text, nonempty_text, directive_text, section_header, text_property,
                    term_property, tokens_property, unknown_property, bad_line, directive, line, end_of_line,
                    statement, file)

}  // namespace fuzzynav::dsl::detail::fll_parser
