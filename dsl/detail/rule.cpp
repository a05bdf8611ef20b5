// SPDX-License-Identifier: GPL-3.0-or-later
// Instantiates the rule-language grammar (the only translation unit that compiles it).
#include "dsl/detail/config.hpp"
#include "dsl/detail/rule_def.hpp"

namespace fuzzynav::dsl::detail {
namespace rule_parser {
BOOST_SPIRIT_INSTANTIATE(rule_type, Iterator, context_type)
}  // namespace rule_parser

const rule_parser::rule_type& rule_grammar() { return rule_parser::rule; }
}  // namespace fuzzynav::dsl::detail
