// SPDX-License-Identifier: GPL-3.0-or-later
// Fusion adaptation of the formula syntax tree.
#pragma once

#include <boost/fusion/include/adapt_struct.hpp>

#include "dsl/detail/formula_ast.hpp"

BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::formula_ast::Prefix, op, operand)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::formula_ast::Call, name, arguments)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::formula_ast::Tail, op, operand)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::formula_ast::Expression, first, rest)
