// SPDX-License-Identifier: GPL-3.0-or-later
// The FCL grammar (declaration; defined in fcl_def.hpp, instantiated in fcl.cpp).
#pragma once

#include <boost/spirit/home/x3.hpp>

#include "dsl/detail/fcl_ast.hpp"

namespace fuzzynav::dsl::detail::fcl_parser {
struct file_class;
using file_type = x3::rule<file_class, fcl_ast::File>;
BOOST_SPIRIT_DECLARE(file_type)
}  // namespace fuzzynav::dsl::detail::fcl_parser

namespace fuzzynav::dsl::detail {
const fcl_parser::file_type& fcl_grammar();
}
