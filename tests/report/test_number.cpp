// SPDX-License-Identifier: GPL-3.0-or-later
// report/detail/number.hpp: the one number formatter behind svg_number, format_tick,
// format_number and the maps. Its text must be printf's in the "C" locale (the formatters used
// snprintf before, and the reports must stay byte-identical), so printf is the oracle here.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "report/detail/number.hpp"

namespace {

std::string printf_text(const char* format, int precision, double value) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, format, precision, value);
  return buffer;
}

const std::vector<double> kValues = {
    0.0,     -0.0,  1.0,     -1.0,        0.5,  2.5,       0.125,
    -0.0001, 1e-7,  123.456, -98765.4321, 1e15, 1.0 / 3.0, 2.0 / 3.0,
    0.005,   0.015, 1e-300,  5e-324,      1e21, -1e300,    std::numeric_limits<double>::max()};

}  // namespace

TEST_CASE("fixed_text writes what printf's %.*f writes, for every precision 0 to 15", "[report][number]") {
  using fuzzynav::report::detail::fixed_text;
  for (double value : kValues)
    for (int decimals = 0; decimals <= 15; ++decimals) {
      INFO(value << " with " << decimals << " decimals");
      CHECK(fixed_text(value, decimals) == printf_text("%.*f", decimals, value));
    }
  // Out-of-range precisions are clamped to [0, 15].
  CHECK(fixed_text(1.25, -3) == "1");
  CHECK(fixed_text(1.0 / 3.0, 40) == printf_text("%.*f", 15, 1.0 / 3.0));
  // The largest double in full: 309 integer digits, no truncation (the old buffers held 47).
  CHECK(fixed_text(std::numeric_limits<double>::max(), 2).size() == 309 + 3);
}

TEST_CASE("significant_text writes what printf's %.*g writes", "[report][number]") {
  using fuzzynav::report::detail::significant_text;
  for (double value : kValues)
    for (int digits = 1; digits <= 17; ++digits) {
      INFO(value << " with " << digits << " digits");
      CHECK(significant_text(value, digits) == printf_text("%.*g", digits, value));
    }
}

TEST_CASE("non-finite values are written as printf writes them", "[report][number]") {
  using namespace fuzzynav::report::detail;
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(fixed_text(inf, 2) == "inf");
  CHECK(fixed_text(-inf, 2) == "-inf");
  CHECK(significant_text(inf, 6) == "inf");
  CHECK(fixed_text(std::numeric_limits<double>::quiet_NaN(), 3) ==
        printf_text("%.*f", 3, std::numeric_limits<double>::quiet_NaN()));
}

TEST_CASE("without_negative_zero drops the sign of a text that rounds to zero only", "[report][number]") {
  using fuzzynav::report::detail::without_negative_zero;
  CHECK(without_negative_zero("-0") == "0");
  CHECK(without_negative_zero("-0.00") == "0.00");
  CHECK(without_negative_zero("-0.01") == "-0.01");
  CHECK(without_negative_zero("-10") == "-10");
  CHECK(without_negative_zero("-1e-05") == "-1e-05");
  CHECK(without_negative_zero("0.00") == "0.00");
  CHECK(without_negative_zero("-inf") == "-inf");
  CHECK(without_negative_zero("") == "");
}
