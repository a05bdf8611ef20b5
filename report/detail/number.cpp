// SPDX-License-Identifier: GPL-3.0-or-later
#include "report/detail/number.hpp"

#include <algorithm>
#include <charconv>

namespace fuzzynav::report::detail {
namespace {

// The longest fixed text: a sign, 309 integer digits (DBL_MAX), a point and 15 decimals.
constexpr std::size_t kBufferSize = 352;

std::string to_text(double value, std::chars_format format, int precision) {
  char buffer[kBufferSize];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, format, precision);
  return std::string(buffer, result.ptr);  // cannot overflow: kBufferSize holds the longest
}

}  // namespace

std::string fixed_text(double value, int decimals) {
  return to_text(value, std::chars_format::fixed, std::clamp(decimals, 0, 15));
}

std::string significant_text(double value, int digits) {
  return to_text(value, std::chars_format::general, std::clamp(digits, 1, 17));
}

std::string without_negative_zero(std::string text) {
  if (!text.empty() && text.front() == '-' && text.size() > 1 &&
      text.find_first_not_of("-0.", 1) == std::string::npos)
    text.erase(0, 1);
  return text;
}

}  // namespace fuzzynav::report::detail
