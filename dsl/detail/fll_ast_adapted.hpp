// SPDX-License-Identifier: GPL-3.0-or-later
// Fusion adaptation of the FLL syntax tree (leaf nodes are filled by semantic actions).
#pragma once

#include <boost/fusion/include/adapt_struct.hpp>

#include "dsl/detail/fll_ast.hpp"

BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::fll_ast::SectionHeader, kind, name)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::fll_ast::TextProperty, key, value)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::fll_ast::TermProperty, name, values)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::fll_ast::TokensProperty, key, values)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::fll_ast::UnknownProperty, key, value)
BOOST_FUSION_ADAPT_STRUCT(fuzzynav::dsl::detail::fll_ast::Directive, key, value)
