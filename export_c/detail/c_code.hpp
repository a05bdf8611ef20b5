// SPDX-License-Identifier: GPL-3.0-or-later
// The pieces of C text the exporter writes: number literals that read back exactly, the
// precision of the generated code (double or float), and the library of small static helper
// functions (fuzzylite's tolerant comparisons, NaN-ignoring min/max, the norms and hedges),
// of which a generated file contains only those it calls (an unused static function is a
// -Wunused-function warning). Private to export_c/.
#pragma once

#include <cstddef>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::export_c::detail {

// The arithmetic of the generated code.
struct Scalar {
  bool single = false;  // float instead of double

  std::string type() const { return single ? "float" : "double"; }
  // A literal that the C compiler reads back as exactly `value` (rounded to float first when
  // single): the shortest round-trip decimal, ".0" added where it would read as an integer,
  // negative values parenthesized, INFINITY and NAN (math.h) for the special values.
  std::string literal(double value) const;
  // A libm function of this precision: "exp" or "expf".
  std::string fn(std::string_view name) const;
};

// The helper functions a generated file uses, emitted once each, dependencies first.
//
// Every file-scope name of a generated .c file starts with the controller's name (`prefix`),
// so that the files of several controllers can be compiled as one translation unit: a helper
// known here as "fz_min" is written as "PREFIX_min".
class Helpers {
 public:
  explicit Helpers(std::string prefix) : prefix_(std::move(prefix)) {}

  // Marks `name` (and what it calls) as used and returns its C name, for writing calls inline:
  // e.g. code += helpers.use("fz_min") + "(a, b)".
  std::string use(const std::string& name);
  bool used(const std::string& name) const { return used_.count(name) != 0; }
  // The definitions of every used helper, in dependency order.
  std::string definitions(const Scalar& scalar) const;

  // A file-scope name of the generated file: PREFIX_name.
  const std::string& prefix() const { return prefix_; }
  std::string local(const std::string& name) const { return prefix_ + "_" + name; }
  // A macro name of the generated file: PREFIX (in upper case) _name.
  std::string macro(const std::string& name) const;

 private:
  std::string prefix_;
  std::set<std::string> used_;
};

// Helper names of the operators (fuzzylite 6 semantics, operators.hpp).
std::string tnorm_helper(fuzzy::TNorm norm);
std::string snorm_helper(fuzzy::SNorm norm);
std::string hedge_helper(fuzzy::Hedge hedge);

// "NAME(a, b)" with `name` marked used.
std::string call(Helpers& helpers, const std::string& name, const std::string& a, const std::string& b);
std::string call(Helpers& helpers, const std::string& name, const std::string& a);

// A C string literal of `text` (escapes quotes, backslashes and control bytes; splits
// trigraph-like "??" so that no compiler reads a trigraph).
std::string string_literal(std::string_view text);
// `text` made safe inside a /* ... */ comment (no "*/", no control characters, one line).
std::string comment_text(std::string_view text);

// An array initializer "{a, b, c}" of literals, `per_line` values a line, indented by `indent`.
std::string array_initializer(const Scalar& scalar, const std::vector<double>& values, std::size_t per_line,
                              std::string_view indent);

}  // namespace fuzzynav::export_c::detail
