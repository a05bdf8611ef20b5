// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzylite 6's formula language (the Function term), as its Function::toPostfix reads it,
// written as a grammar with the same precedence and associativity:
//
//   formula = disjunction
//   disjunction = conjunction ("or" conjunction)*          precedence 50
//   conjunction = sum ("and" sum)*                         60
//   sum         = product (("+" | "-") product)*           70, left-associative
//   product     = power (("*" | "/" | "%") power)*         80, left-associative
//   power       = prefix ("^" power)?                      90, right-associative
//   prefix      = ("~" | "!") prefix | primary             100: ~x^2 is (~x)^2, as in fuzzylite
//   primary     = "(" formula ")" | name "(" formula ("," formula)* ")" | word
//
// A word is what fuzzylite's tokenizer keeps between blanks, parentheses, commas and operator
// characters: a number if fuzzylite's Op::toScalar reads it, else a name. So `-` is always
// subtraction (fuzzylite has no unary minus: `~` negates), and `1e-3` is `1e` minus 3.
#pragma once

#include <boost/spirit/home/x3.hpp>
#include <boost/spirit/home/x3/support/utility/annotate_on_success.hpp>

#include "dsl/detail/config.hpp"
#include "dsl/detail/error_handler.hpp"
#include "dsl/detail/formula.hpp"
#include "dsl/detail/formula_ast.hpp"
#include "dsl/detail/formula_ast_adapted.hpp"

namespace fuzzynav::dsl::detail::formula_parser {
using x3::char_;
using x3::lexeme;
using x3::lit;
using x3::raw;

struct set_word {
  template <typename Context>
  void operator()(const Context& context) const {
    const auto& range = x3::_attr(context);
    auto& node = x3::_val(context);
    node.text.assign(range.begin(), range.end());
    x3::get<x3::error_handler_tag>(context).get().tag(node, range.begin(), range.end());
  }
};

// fuzzylite spaces these out before tokenizing (Function::space).
const auto separator = char_("(),!~^*/%+-") | ascii_space;
const auto word_chars = +(char_ - separator);

struct prefix_class : x3::annotate_on_success {};
struct call_class : x3::annotate_on_success {};
struct formula_class : report_and_fail {};

const x3::rule<class word_class, formula_ast::Word> word = "a number or a variable";
const x3::rule<class name_class, formula_ast::Word> function_name = "a function name";
const x3::rule<class prefix_op_class, formula_ast::Word> prefix_op = "'~' or '!'";
const x3::rule<class or_op_class, formula_ast::Word> or_op = "'or'";
const x3::rule<class and_op_class, formula_ast::Word> and_op = "'and'";
const x3::rule<class sum_op_class, formula_ast::Word> sum_op = "'+' or '-'";
const x3::rule<class product_op_class, formula_ast::Word> product_op = "'*', '/' or '%'";
const x3::rule<class power_op_class, formula_ast::Word> power_op = "'^'";
const x3::rule<class close_class> close_parenthesis = "')'";
const x3::rule<class arguments_class, std::vector<formula_ast::Expression>> arguments =
    "the function's arguments";
const x3::rule<call_class, formula_ast::Call> call = "a function call";
const x3::rule<prefix_class, formula_ast::Prefix> prefix_expression = "an operand";
const x3::rule<class primary_class, formula_ast::Operand> primary =
    "an operand (a number, a variable, a function call or '(')";
const x3::rule<class operand_class, formula_ast::Operand> operand =
    "an operand (a number, a variable, a function call or '(')";
const x3::rule<class power_class, formula_ast::Expression> power = "an operand";
const x3::rule<class power_tail_class, formula_ast::Tail> power_tail = "an exponent after '^'";
const x3::rule<class product_class, formula_ast::Expression> product = "an operand";
const x3::rule<class product_tail_class, formula_ast::Tail> product_tail = "an operand";
const x3::rule<class sum_class, formula_ast::Expression> sum = "an operand";
const x3::rule<class sum_tail_class, formula_ast::Tail> sum_tail = "an operand";
const x3::rule<class conjunction_class, formula_ast::Expression> conjunction = "an operand";
const x3::rule<class conjunction_tail_class, formula_ast::Tail> conjunction_tail = "an operand after 'and'";
const x3::rule<class disjunction_class, formula_ast::Expression> disjunction = "an operand";
const x3::rule<class disjunction_tail_class, formula_ast::Tail> disjunction_tail = "an operand after 'or'";
const x3::rule<class end_class> end_of_formula = "an operator or the end of the formula";
const formula_type formula = "a formula";

const auto keyword = [](const char* text) { return lexeme[lit(text) >> !(char_ - separator)]; };

const auto word_def = !keyword("and") >> !keyword("or") >> lexeme[raw[word_chars]][set_word{}];
const auto function_name_def = !keyword("and") >> !keyword("or") >> lexeme[raw[word_chars]][set_word{}];
const auto prefix_op_def = raw[char_("~!")][set_word{}];
const auto or_op_def = raw[keyword("or")][set_word{}];
const auto and_op_def = raw[keyword("and")][set_word{}];
const auto sum_op_def = raw[char_("+-")][set_word{}];
const auto product_op_def = raw[char_("*/%")][set_word{}];
const auto power_op_def = raw[char_('^')][set_word{}];
const auto close_parenthesis_def = lit(')');

const auto arguments_def = disjunction % ',';
const auto call_def = function_name >> '(' >> arguments > close_parenthesis;
const auto prefix_expression_def = prefix_op > operand;
const auto primary_def = ('(' > disjunction > close_parenthesis) | call | word;
const auto operand_def = prefix_expression | primary;
const auto power_tail_def = power_op > power;
const auto power_def = operand >> -power_tail;
const auto product_tail_def = product_op > power;
const auto product_def = power >> *product_tail;
const auto sum_tail_def = sum_op > product;
const auto sum_def = product >> *sum_tail;
const auto conjunction_tail_def = and_op > sum;
const auto conjunction_def = sum >> *conjunction_tail;
const auto disjunction_tail_def = or_op > conjunction;
const auto disjunction_def = conjunction >> *disjunction_tail;
const auto end_of_formula_def = x3::eoi;
const auto formula_def = disjunction > end_of_formula;

BOOST_SPIRIT_DEFINE(word, function_name, prefix_op, or_op, and_op, sum_op, product_op, power_op,
                    close_parenthesis, arguments, call, prefix_expression, primary, operand, power_tail,
                    power, product_tail, product, sum_tail, sum, conjunction_tail, conjunction,
                    disjunction_tail, disjunction, end_of_formula, formula)

}  // namespace fuzzynav::dsl::detail::formula_parser
