// SPDX-License-Identifier: GPL-3.0-or-later
// Fusion adaptation of the FCL syntax tree.
#pragma once

#include <boost/fusion/include/adapt_struct.hpp>

#include "dsl/detail/fcl_ast.hpp"

BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::fcl_ast::Statement, keyword, rest)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::fcl_ast::Directive, key, value)
