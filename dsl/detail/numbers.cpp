// SPDX-License-Identifier: GPL-3.0-or-later
#include "dsl/detail/numbers.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>

namespace fuzzynav::dsl::detail {
namespace {
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// [+-]? (digits [. digits?] | . digits) ([eE] [+-]? digits)?
bool is_decimal(std::string_view text) {
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < text.size() && is_digit(text[i])) ++i, ++digits;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && is_digit(text[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < text.size() && is_digit(text[i])) ++i, ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return i == text.size();
}
}  // namespace

ParsedNumber parse_number(std::string_view text) {
  if (text == "nan") return {std::numeric_limits<double>::quiet_NaN(), NumberError::None};
  if (text == "inf") return {std::numeric_limits<double>::infinity(), NumberError::None};
  if (text == "-inf") return {-std::numeric_limits<double>::infinity(), NumberError::None};
  if (!is_decimal(text)) return {0.0, NumberError::NotANumber};
  std::string_view digits = text;
  if (digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) {
    // Underflow to zero or a subnormal is fine (istream agrees); overflow is not a number.
    if (std::abs(value) == std::numeric_limits<double>::infinity() || value == 0.0) {
      // from_chars leaves `value` unspecified on range errors: decide by the exponent's sign.
      const std::size_t e = digits.find_first_of("eE");
      const bool negative_exponent =
          e != std::string_view::npos && e + 1 < digits.size() && digits[e + 1] == '-';
      if (negative_exponent) return {digits.front() == '-' ? -0.0 : 0.0, NumberError::None};
    }
    return {0.0, NumberError::OutOfRange};
  }
  if (error != std::errc() || end != digits.data() + digits.size()) return {0.0, NumberError::NotANumber};
  return {value, NumberError::None};
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value < 0 ? "-inf" : "inf";
  if (value == 0.0) return std::signbit(value) ? "-0.000" : "0.000";
  char buffer[64];
  if (std::abs(value) < 1e15) {
    std::snprintf(buffer, sizeof buffer, "%.3f", value);
    double back = 0.0;
    const std::string_view fixed(buffer);
    std::from_chars(fixed.data(), fixed.data() + fixed.size(), back);
    if (back == value) return std::string(fixed);
  }
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  (void)error;  // 64 bytes always suffice for the shortest representation of a double
  return std::string(buffer, end);
}

std::optional<long long> parse_integer(std::string_view text) {
  if (text.empty()) return std::nullopt;
  std::string_view digits = text;
  if (digits.front() == '+') digits.remove_prefix(1);
  long long value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return value;
}

}  // namespace fuzzynav::dsl::detail
