// SPDX-License-Identifier: GPL-3.0-or-later
// Instantiates the formula grammar (the only translation unit that compiles it).
#include "dsl/detail/config.hpp"
#include "dsl/detail/formula_def.hpp"

namespace fuzzynav::dsl::detail {
namespace formula_parser {
BOOST_SPIRIT_INSTANTIATE(formula_type, Iterator, context_type)
}  // namespace formula_parser

const formula_parser::formula_type& formula_grammar() { return formula_parser::formula; }
}  // namespace fuzzynav::dsl::detail
