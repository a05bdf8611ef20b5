// SPDX-License-Identifier: GPL-3.0-or-later
// Numbers as FLL writes them: fuzzylite's syntax on input, exact round trips on output.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace fuzzynav::dsl::detail {

enum class NumberError { None, NotANumber, OutOfRange };

struct ParsedNumber {
  double value = 0.0;
  NumberError error = NumberError::None;
};

// What fuzzylite 6's Op::toScalar accepts, checked by experiment: an optional sign, decimal
// digits with an optional fraction ("5.", ".5") and exponent, or exactly "nan", "inf", "-inf".
// Anything else ("0x10", "1.5x", "NaN", "+inf", "1e999") is not a number.
ParsedNumber parse_number(std::string_view text);

// The shortest text that reads back as exactly `value`; fuzzylite's three-decimal style
// ("0.250") when that is exact. NaN and infinities as "nan", "inf", "-inf".
std::string format_number(double value);

// A whole number (e.g. a resolution or a count) written as decimal digits.
std::optional<long long> parse_integer(std::string_view text);

}  // namespace fuzzynav::dsl::detail
