// SPDX-License-Identifier: GPL-3.0-or-later
// Instantiates the FLL structure grammar (the only translation unit that compiles it).
#include "dsl/detail/config.hpp"
#include "dsl/detail/fll_def.hpp"

namespace fuzzynav::dsl::detail {
namespace fll_parser {
BOOST_SPIRIT_INSTANTIATE(file_type, Iterator, context_type)
}  // namespace fll_parser

const fll_parser::file_type& fll_grammar() { return fll_parser::file; }
}  // namespace fuzzynav::dsl::detail
