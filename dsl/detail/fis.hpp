// SPDX-License-Identifier: GPL-3.0-or-later
// The .fis grammar (declaration; defined in fis_def.hpp, instantiated in fis.cpp).
#pragma once

#include <boost/spirit/home/x3.hpp>

#include "dsl/detail/fis_ast.hpp"

namespace fuzzynav::dsl::detail::fis_parser {
struct file_class;
using file_type = x3::rule<file_class, fis_ast::File>;
BOOST_SPIRIT_DECLARE(file_type)
}  // namespace fuzzynav::dsl::detail::fis_parser

namespace fuzzynav::dsl::detail {
const fis_parser::file_type& fis_grammar();
}
