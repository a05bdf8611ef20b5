// SPDX-License-Identifier: GPL-3.0-or-later
// The formula grammar of the Function term (declaration; defined in formula_def.hpp,
// instantiated in formula.cpp).
#pragma once

#include <boost/spirit/home/x3.hpp>

#include "dsl/detail/formula_ast.hpp"

namespace fuzzynav::dsl::detail::formula_parser {
struct formula_class;
using formula_type = x3::rule<formula_class, formula_ast::Expression>;
BOOST_SPIRIT_DECLARE(formula_type)
}  // namespace fuzzynav::dsl::detail::formula_parser

namespace fuzzynav::dsl::detail {
const formula_parser::formula_type& formula_grammar();
}
