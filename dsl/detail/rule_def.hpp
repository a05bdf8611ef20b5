// SPDX-License-Identifier: GPL-3.0-or-later
// The rule language, with fuzzylite 6's keywords, precedence and associativity (checked by
// experiment against libfuzzylite: `and` binds tighter than `or`, both left-associative;
// parentheses need no spaces around them; keywords are lower case).
//
//   rule        = "if" disjunction "then" consequent ("and" consequent)* ["with" weight]
//   disjunction = conjunction ("or" conjunction)*
//   conjunction = operand ("and" operand)*
//   operand     = "(" disjunction ")" | proposition
//   proposition = name "is" word+          (hedges, then a term or `any`)
#pragma once

#include <boost/spirit/home/x3.hpp>
#include <boost/spirit/home/x3/support/utility/annotate_on_success.hpp>

#include "dsl/detail/error_handler.hpp"
#include "dsl/detail/rule.hpp"
#include "dsl/detail/rule_ast.hpp"
#include "dsl/detail/rule_ast_adapted.hpp"

namespace fuzzynav::dsl::detail::rule_parser {
using x3::char_;
using x3::lexeme;
using x3::lit;
using x3::raw;

// Words the rule language reserves: never a variable, hedge or term name.
struct reserved_word_table : x3::symbols<int> {
  reserved_word_table() { add("if", 0)("then", 0)("is", 0)("and", 0)("or", 0)("with", 0); }
};
const reserved_word_table reserved_words;

// fuzzylite's name characters (Op::validName keeps [A-Za-z0-9_.]).
const auto name_char = ascii_alnum | char_("_.");
const auto keyword = [](const char* word) { return lexeme[lit(word) >> !name_char]; };

struct set_word {
  template <typename Context>
  void operator()(const Context& context) const {
    const auto& range = x3::_attr(context);
    auto& node = x3::_val(context);
    node.text.assign(range.begin(), range.end());
    x3::get<x3::error_handler_tag>(context).get().tag(node, range.begin(), range.end());
  }
};

struct proposition_class : x3::annotate_on_success {};
struct and_operand_class : x3::annotate_on_success {};
struct conjunction_class : x3::annotate_on_success {};
struct or_operand_class : x3::annotate_on_success {};
struct disjunction_class : x3::annotate_on_success {};
struct rule_class : x3::annotate_on_success, report_and_fail {};

const x3::rule<class name_class, rule_ast::Word> name = "a variable name";
const x3::rule<class hedge_or_term_class, rule_ast::Word> hedge_or_term =
    "a term (or hedges and a term) after 'is'";
// Named, so that a missing term reads as prose (an unnamed `+hedge_or_term` would be reported
// by its mangled C++ type name).
const x3::rule<class hedges_and_term_class, std::vector<rule_ast::Word>> hedges_and_term =
    "a term (or hedges and a term) after 'is'";
const x3::rule<class and_word_class, rule_ast::Word> and_word = "'and'";
const x3::rule<class or_word_class, rule_ast::Word> or_word = "'or'";
const x3::rule<class weight_class, rule_ast::Word> weight = "a weight after 'with'";
const x3::rule<class if_class> if_keyword = "'if'";
const x3::rule<class is_class> is_keyword = "'is'";
const x3::rule<class then_class> then_keyword = "'then'";
const x3::rule<class close_class> close_parenthesis = "')'";
const x3::rule<class end_class> end_of_rule = "end of rule";
const x3::rule<proposition_class, rule_ast::Proposition> proposition = "a proposition ('variable is term')";
const x3::rule<class operand_class, rule_ast::Operand> operand = "a proposition ('variable is term')";
const x3::rule<and_operand_class, rule_ast::AndOperand> and_operand = "a proposition after 'and'";
const x3::rule<conjunction_class, rule_ast::Conjunction> conjunction = "a proposition";
const x3::rule<or_operand_class, rule_ast::OrOperand> or_operand = "a proposition after 'or'";
const x3::rule<disjunction_class, rule_ast::Disjunction> disjunction = "a proposition";
const x3::rule<class consequents_class, std::vector<rule_ast::Proposition>> consequents =
    "a proposition ('variable is term') after 'then'";
const x3::rule<class consequent_class, rule_ast::Proposition> consequent =
    "a proposition ('variable is term') after 'and'";
const rule_type rule = "a rule";

const auto word = lexeme[raw[+name_char]];
const auto reserved = lexeme[reserved_words >> !name_char];

const auto name_def = !reserved >> word[set_word{}];
// A hedge or term: not a keyword, and not the variable of the next proposition (`x is A y is B`
// is missing an operator before `y`, not a term `y`).
const auto hedge_or_term_def = !reserved >> word[set_word{}] >> !keyword("is");
const auto hedges_and_term_def = +hedge_or_term;
const auto and_word_def = lexeme[raw[lit("and") >> !name_char]][set_word{}];
const auto or_word_def = lexeme[raw[lit("or") >> !name_char]][set_word{}];
const auto weight_def = lexeme[raw[+ascii_graph]][set_word{}];
const auto if_keyword_def = keyword("if");
const auto is_keyword_def = keyword("is");
const auto then_keyword_def = keyword("then");
const auto close_parenthesis_def = lit(')');
const auto end_of_rule_def = x3::eoi;

const auto proposition_def = name > is_keyword > hedges_and_term;
const auto operand_def = ('(' > disjunction > close_parenthesis) | proposition;
const auto and_operand_def = and_word > operand;
const auto conjunction_def = operand >> *and_operand;
const auto or_operand_def = or_word > conjunction;
const auto disjunction_def = conjunction >> *or_operand;
const auto consequent_def = proposition;
const auto consequents_def = proposition >> *(keyword("and") > consequent);
const auto rule_def = if_keyword > disjunction > then_keyword > consequents >
                      -(keyword("with") > weight) > end_of_rule;

BOOST_SPIRIT_DEFINE(name, hedge_or_term, hedges_and_term, and_word, or_word, weight, if_keyword, is_keyword,
                    then_keyword, close_parenthesis, end_of_rule, proposition, operand, and_operand,
                    conjunction, or_operand, disjunction, consequents, consequent, rule)

}  // namespace fuzzynav::dsl::detail::rule_parser
