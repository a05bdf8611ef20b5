// SPDX-License-Identifier: GPL-3.0-or-later
// The one number formatter of report/: every number an SVG document, a plot, a map or an HTML
// table writes is converted here (std::to_chars: no locale, no buffer truncation). The public
// functions (svg_number, format_tick, format_number, the map's coordinates) differ only in what
// they do with non-finite values and a negative zero, which each documents.
#pragma once

#include <string>

namespace fuzzynav::report::detail {

// `decimals` places, clamped to [0, 15]: the text of printf's "%.*f" in the "C" locale
// ("nan", "-nan", "inf", "-inf" for non-finite values).
std::string fixed_text(double value, int decimals);

// `digits` significant digits (at least 1), trailing zeros dropped: the text of printf's "%.*g"
// in the "C" locale.
std::string significant_text(double value, int digits);

// A number's text that rounds to zero with a sign ("-0", "-0.00") loses the sign; any other
// text is returned unchanged.
std::string without_negative_zero(std::string text);

}  // namespace fuzzynav::report::detail
