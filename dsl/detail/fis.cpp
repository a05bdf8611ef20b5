// SPDX-License-Identifier: GPL-3.0-or-later
// Instantiates the .fis grammar (the only translation unit that compiles it).
#include "dsl/detail/config.hpp"
#include "dsl/detail/fis_def.hpp"

namespace fuzzynav::dsl::detail {
namespace fis_parser {
BOOST_SPIRIT_INSTANTIATE(file_type, Iterator, context_type)
}  // namespace fis_parser

const fis_parser::file_type& fis_grammar() { return fis_parser::file; }
}  // namespace fuzzynav::dsl::detail
