// SPDX-License-Identifier: GPL-3.0-or-later
// Parser configuration of the X3 grammars: iterator, skippers and contexts, shared by each
// grammar's definition (instantiated in its own .cpp) and the code that calls it.
#pragma once

#include <boost/spirit/home/x3.hpp>

#include <functional>
#include <type_traits>

#include "dsl/detail/error_handler.hpp"

namespace fuzzynav::dsl::detail {

// ASCII character classes for the grammars. X3's own (x3::alnum, x3::space, x3::blank, ...,
// the `standard` encoding) pass a byte >= 0x80 of a signed char to <cctype> as a negative int:
// undefined behaviour, and a BOOST_ASSERT that aborts in builds with assertions (a UTF-8 `é`
// in a rulebase crashed the debug build; found by fuzz/fuzz_rule). These sets match the same
// ASCII characters as the C locale's classes and no byte >= 0x80.
inline const auto ascii_alpha = x3::char_("a-zA-Z");
inline const auto ascii_alnum = x3::char_("a-zA-Z0-9");
inline const auto ascii_blank = x3::char_(" \t");
inline const auto ascii_space = x3::char_(" \t\n\v\f\r");
inline const auto ascii_graph = x3::char_('\x21', '\x7e');

namespace fll_parser {
// Between tokens of an FLL line: blanks, a stray CR, and a `#` comment up to the end of the
// line (fuzzylite's importer strips comments anywhere, even inside a description).
inline const auto skipper = ascii_blank | x3::lit('\r') | (x3::lit('#') >> *(x3::char_ - x3::eol));
using skipper_type = std::remove_cv_t<decltype(skipper)>;
using phrase_context_type = x3::phrase_parse_context<skipper_type>::type;
using context_type =
    x3::context<x3::error_handler_tag, std::reference_wrapper<ErrorHandler>, phrase_context_type>;
}  // namespace fll_parser

namespace rule_parser {
// A rule is one line in FLL, but a JSON string may hold line breaks: any white space.
inline const auto skipper = ascii_space;
using skipper_type = std::remove_cv_t<decltype(skipper)>;
using phrase_context_type = x3::phrase_parse_context<skipper_type>::type;
using context_type =
    x3::context<x3::error_handler_tag, std::reference_wrapper<ErrorHandler>, phrase_context_type>;
}  // namespace rule_parser

namespace formula_parser {
// Between the words of a formula: any white space (JSON strings may hold line breaks).
inline const auto skipper = ascii_space;
using skipper_type = std::remove_cv_t<decltype(skipper)>;
using phrase_context_type = x3::phrase_parse_context<skipper_type>::type;
using context_type =
    x3::context<x3::error_handler_tag, std::reference_wrapper<ErrorHandler>, phrase_context_type>;
}  // namespace formula_parser

namespace fcl_parser {
// Between the statements of an FCL file: white space and comments. `//` and `#` run to the end
// of the line, `%` too (fuzzylite's importer skips lines starting with it); `(* ... *)` is IEC
// 61131-3's comment, `/* ... */` jFuzzyLogic's. `//@` starts a directive, not a comment.
inline const auto skipper = ascii_space | (x3::lit("//") >> !x3::lit('@') >> *(x3::char_ - x3::eol)) |
                            (x3::lit('#') >> *(x3::char_ - x3::eol)) |
                            (x3::lit('%') >> *(x3::char_ - x3::eol)) |
                            (x3::lit("(*") >> *(x3::char_ - x3::lit("*)")) >> x3::lit("*)")) |
                            (x3::lit("/*") >> *(x3::char_ - x3::lit("*/")) >> x3::lit("*/"));
using skipper_type = std::remove_cv_t<decltype(skipper)>;
using phrase_context_type = x3::phrase_parse_context<skipper_type>::type;
using context_type =
    x3::context<x3::error_handler_tag, std::reference_wrapper<ErrorHandler>, phrase_context_type>;
}  // namespace fcl_parser

namespace fis_parser {
// Between tokens of a .fis line: blanks and a stray CR (comments are whole lines).
inline const auto skipper = ascii_blank | x3::lit('\r');
using skipper_type = std::remove_cv_t<decltype(skipper)>;
using phrase_context_type = x3::phrase_parse_context<skipper_type>::type;
using context_type =
    x3::context<x3::error_handler_tag, std::reference_wrapper<ErrorHandler>, phrase_context_type>;
}  // namespace fis_parser

}  // namespace fuzzynav::dsl::detail
