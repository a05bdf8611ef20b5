// SPDX-License-Identifier: GPL-3.0-or-later
// The error handler shared by the X3 grammars (FLL structure, rule language): it tags AST
// nodes with their source positions (x3::annotate_on_success calls `tag`) and records syntax
// errors as "expected WHAT, found 'TOKEN'" at the offending byte offset.
#pragma once

#include <boost/spirit/home/x3.hpp>
#include <boost/spirit/home/x3/support/ast/position_tagged.hpp>
#include <boost/spirit/home/x3/support/utility/annotate_on_success.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "dsl/detail/source.hpp"

namespace fuzzynav::dsl::detail {
namespace x3 = boost::spirit::x3;

using Iterator = const char*;

struct SyntaxError {
  std::size_t offset = 0;
  std::string message;
};

class ErrorHandler {
 public:
  // `end_name` describes the end of the parsed text in messages ("end of line", "end of rule").
  ErrorHandler(Iterator first, Iterator last, std::string end_name = "end of line")
      : positions_(first, last), first_(first), last_(last), end_name_(std::move(end_name)) {}

  template <typename Ast>
  void tag(Ast& ast, Iterator first, Iterator last) {
    positions_.annotate(ast, first, last);
  }
  // Byte offset (from the start of the parsed text) where a tagged node begins / ends.
  std::size_t begin_of(const x3::position_tagged& ast) const {
    return ast.id_first < 0 ? kNoOffset
                            : static_cast<std::size_t>(positions_.position_of(ast).begin() - first_);
  }
  std::size_t end_of(const x3::position_tagged& ast) const {
    return ast.id_last < 0 ? kNoOffset : static_cast<std::size_t>(positions_.position_of(ast).end() - first_);
  }

  // Records "expected WHAT, found ..." at `where` (after blanks).
  void expected(Iterator where, const std::string& what);

  Iterator first() const { return first_; }
  Iterator last() const { return last_; }
  const std::vector<SyntaxError>& errors() const { return errors_; }

 private:
  x3::position_cache<std::vector<Iterator>> positions_;
  Iterator first_;
  Iterator last_;
  std::string end_name_;
  std::vector<SyntaxError> errors_;
};

// on_error for the FLL statement rule: report, skip to the next line, and go on parsing, so
// that every line's syntax errors are reported in one run.
struct recover_at_next_line {
  template <typename It, typename Exception, typename Context>
  x3::error_handler_result on_error(It& first, const It& last, const Exception& failure,
                                    const Context& context) {
    ErrorHandler& handler = x3::get<x3::error_handler_tag>(context).get();
    handler.expected(failure.where(), failure.which());
    while (first != last && *first != '\n') ++first;
    if (first != last) ++first;
    return x3::error_handler_result::accept;
  }
};

// on_error for the top rule of the rule language: report the first error and stop.
struct report_and_fail {
  template <typename It, typename Exception, typename Context>
  x3::error_handler_result on_error(It&, const It&, const Exception& failure, const Context& context) {
    ErrorHandler& handler = x3::get<x3::error_handler_tag>(context).get();
    handler.expected(failure.where(), failure.which());
    return x3::error_handler_result::fail;
  }
};

}  // namespace fuzzynav::dsl::detail
