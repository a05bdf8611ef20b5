// SPDX-License-Identifier: GPL-3.0-or-later
// The rule-language grammar (declaration; defined in rule_def.hpp, instantiated in rule.cpp).
// It serves FLL `rule:` lines and the rule strings of JSON rulebases.
#pragma once

#include <boost/spirit/home/x3.hpp>

#include "dsl/detail/rule_ast.hpp"

namespace fuzzynav::dsl::detail::rule_parser {
struct rule_class;
using rule_type = x3::rule<rule_class, rule_ast::Rule>;
BOOST_SPIRIT_DECLARE(rule_type)
}  // namespace fuzzynav::dsl::detail::rule_parser

namespace fuzzynav::dsl::detail {
const rule_parser::rule_type& rule_grammar();
}
