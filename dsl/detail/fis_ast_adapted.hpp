// SPDX-License-Identifier: GPL-3.0-or-later
// Fusion adaptation of the .fis syntax tree (leaf nodes are filled by semantic actions).
#pragma once

#include <boost/fusion/include/adapt_struct.hpp>

#include "dsl/detail/fis_ast.hpp"

BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::fis_ast::Array, open, items)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::fis_ast::Membership, name, type, parameters)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::fis_ast::KeyValue, key, value)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::fis_ast::RuleLine, antecedent, consequent, weight,
                          connective)
