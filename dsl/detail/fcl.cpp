// SPDX-License-Identifier: GPL-3.0-or-later
// Instantiates the FCL grammar (the only translation unit that compiles it).
#include "dsl/detail/config.hpp"
#include "dsl/detail/fcl_def.hpp"

namespace fuzzynav::dsl::detail {
namespace fcl_parser {
BOOST_SPIRIT_INSTANTIATE(file_type, Iterator, context_type)
}  // namespace fcl_parser

const fcl_parser::file_type& fcl_grammar() { return fcl_parser::file; }
}  // namespace fuzzynav::dsl::detail
