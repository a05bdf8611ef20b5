// SPDX-License-Identifier: GPL-3.0-or-later
// Fusion adaptation of the rule syntax tree (Word is filled by a semantic action).
#pragma once

#include <boost/fusion/include/adapt_struct.hpp>

#include "dsl/detail/rule_ast.hpp"

BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::rule_ast::Proposition, variable, words)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::rule_ast::AndOperand, keyword, operand)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::rule_ast::Conjunction, first, rest)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::rule_ast::OrOperand, keyword, operand)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::rule_ast::Disjunction, first, rest)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::rule_ast::Rule, antecedent, consequents, weight)
