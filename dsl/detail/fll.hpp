// SPDX-License-Identifier: GPL-3.0-or-later
// The FLL structure grammar (declaration; defined in fll_def.hpp, instantiated in fll.cpp).
#pragma once

#include <boost/spirit/home/x3.hpp>

#include "dsl/detail/fll_ast.hpp"

namespace fuzzynav::dsl::detail::fll_parser {
struct file_class;
using file_type = x3::rule<file_class, fll_ast::File>;
BOOST_SPIRIT_DECLARE(file_type)
}  // namespace fuzzynav::dsl::detail::fll_parser

namespace fuzzynav::dsl::detail {
const fll_parser::file_type& fll_grammar();
}
