// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include "report/svg.hpp"

using namespace fuzzynav::report;

TEST_CASE("xml_escape escapes the five XML specials", "[svg]") {
  CHECK(xml_escape("a<b & \"c\" 'd'>") == "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
}

TEST_CASE("an SVG document is one svg element with escaped text", "[svg]") {
  SvgDocument svg(200, 100);
  svg.line(0, 0, 10, 10, "black");
  svg.text(5, 5, "speed < 1 m/s");
  const std::string out = svg.str();
  CHECK(out.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0) == 0);
  CHECK(out.find("speed &lt; 1 m/s") != std::string::npos);
  CHECK(out.find("</svg>\n") == out.size() - 7);
}
