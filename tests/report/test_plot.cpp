// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "report/plot.hpp"
#include "xml_check.hpp"

using namespace fuzzynav::report;
using fuzzynav::test::check_xml;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> texts(const fuzzynav::test::XmlCheck& xml) {
  std::vector<std::string> out;
  for (const auto& e : xml.elements)
    if (e.name == "text") out.push_back(e.text);
  return out;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// Every id in the document is unique and every url(#id) reference (clip-path, fill, ...) points
// to one of them. `clipped`: the document clips its series to the plot area (line charts), so it
// must have at least one reference, else the check could pass on a document that has none; a
// surface plot draws its cells unclipped and must have neither ids nor references.
void check_ids(const fuzzynav::test::XmlCheck& xml, bool clipped) {
  std::set<std::string> ids;
  for (const auto& e : xml.elements) {
    const auto it = e.attributes.find("id");
    if (it != e.attributes.end()) CHECK(ids.insert(it->second).second);
  }
  std::size_t references = 0;
  for (const auto& e : xml.elements)
    for (const auto& [name, value] : e.attributes) {
      const auto start = value.find("url(#");
      if (start == std::string::npos) continue;
      const auto end = value.find(')', start);
      REQUIRE(end != std::string::npos);
      INFO(name << "=\"" << value << "\"");
      CHECK(ids.count(value.substr(start + 5, end - start - 5)) == 1);
      ++references;
    }
  if (clipped) {
    CHECK(references > 0);
    CHECK(!ids.empty());
  } else {
    CHECK(references == 0);
    CHECK(ids.empty());
  }
}

LineChart two_series_chart() {
  LineChart chart;
  chart.title = "Speed & yaw rate <test>";
  chart.x = {"time", "s", std::nullopt};
  chart.y = {"value", "", std::nullopt};
  Series speed{"speed [m/s]", {}, "", 1.5, LineStyle::Solid};
  Series yaw{"yaw rate \"r\"", {}, "", 1.5, LineStyle::Dashed};
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.46 * k;
    speed.points.emplace_back(t, std::sin(t / 5));
    yaw.points.emplace_back(t, 0.5 * std::cos(t / 3));
  }
  chart.series = {speed, yaw};
  return chart;
}

}  // namespace

TEST_CASE("nice ticks on the navigator's ranges", "[plot][ticks]") {
  SECTION("proximity [0, 3] m: steps of 0.5") {
    const Ticks t = nice_ticks(0, 3);
    CHECK(t.step == Approx(0.5));
    CHECK(t.decimals == 1);
    REQUIRE(t.values.size() == 7);
    CHECK(t.values.front() == Approx(0.0));
    CHECK(t.values.back() == Approx(3.0));
  }
  SECTION("course [-1.57, 1.57] rad: -1.5 to 1.5, zero exactly") {
    const Ticks t = nice_ticks(-1.57, 1.57);
    CHECK(t.step == Approx(0.5));
    REQUIRE(t.values.size() == 7);
    CHECK(t.values.front() == Approx(-1.5));
    CHECK(t.values[3] == 0.0);
    CHECK(format_tick(t.values[3], t.decimals) == "0.0");
  }
  SECTION("a 46 s trip: steps of 10 within the range") {
    const Ticks t = nice_ticks(0, 46);
    CHECK(t.step == Approx(10.0));
    CHECK(t.decimals == 0);
    CHECK(t.values == std::vector<double>{0, 10, 20, 30, 40});
  }
  SECTION("small ranges get enough decimals to tell ticks apart") {
    const Ticks t = nice_ticks(0, 0.001);
    CHECK(t.step == Approx(0.0002));
    CHECK(t.decimals == 4);
    std::set<std::string> labels;
    for (double v : t.values) labels.insert(format_tick(v, t.decimals));
    CHECK(labels.size() == t.values.size());
  }
  SECTION("every tick is a multiple of the step inside the range") {
    for (const auto& [lo, hi] :
         std::vector<std::pair<double, double>>{{-2, 2}, {-1, 3}, {0.13, 46.2}, {-7e5, 3e6}}) {
      const Ticks t = nice_ticks(lo, hi);
      INFO(lo << " .. " << hi);
      CHECK(t.values.size() >= 3);
      CHECK(t.values.size() <= 13);
      for (double v : t.values) {
        CHECK(v >= lo - 1e-9 * std::fabs(hi - lo));
        CHECK(v <= hi + 1e-9 * std::fabs(hi - lo));
        // |v / step - round| below 1e-9: ticks are exact multiples up to rounding
        CHECK(std::fabs(v / t.step - std::round(v / t.step)) < 1e-9);
      }
    }
  }
  SECTION("a degenerate range still has ticks around its value") {
    const Ticks t = nice_ticks(2, 2);
    REQUIRE_FALSE(t.values.empty());
    CHECK(t.values.front() <= 2.0);
    CHECK(t.values.back() >= 2.0);
  }
}

TEST_CASE("nice_range widens data ranges to tick multiples", "[plot][ticks]") {
  const Range r = nice_range(0.13, 46.2);
  CHECK(r.min == Approx(0.0));
  CHECK(r.max == Approx(50.0));
  const Range s = nice_range(-0.93, 1.24);
  CHECK(s.min == Approx(-1.0));
  CHECK(s.max == Approx(1.5));
}

TEST_CASE("format_tick never writes a negative zero", "[plot][ticks]") {
  CHECK(format_tick(-0.0001, 2) == "0.00");
  CHECK(format_tick(-0.0, 0) == "0");
  CHECK(format_tick(-0.5, 1) == "-0.5");
  CHECK(format_tick(1.5, 1) == "1.5");
}

TEST_CASE("a line chart is a well-formed SVG with one polyline per series", "[plot][chart]") {
  const LineChart chart = two_series_chart();
  const std::string out = render_svg(chart, {640, 400});
  const auto xml = check_xml(out);
  INFO(xml.error);
  REQUIRE(xml.ok);
  CHECK(xml.root == "svg");
  CHECK(out.find("viewBox=\"0 0 640 400\"") != std::string::npos);
  CHECK(xml.count("polyline") == 2);
  CHECK(xml.count("title") == 1);
  const auto labels = texts(xml);
  // Title, legend and axis titles come out escaped and read back as the original text.
  CHECK(contains(labels, "Speed &amp; yaw rate &lt;test&gt;"));
  CHECK(contains(labels, "yaw rate &quot;r&quot;"));
  CHECK(contains(labels, "time [s]"));
  CHECK(contains(labels, "value"));
  // x data 0..46 widened to 0..50 with steps of 10.
  CHECK(contains(labels, "0"));
  CHECK(contains(labels, "50"));
  check_ids(xml, true);
}

TEST_CASE("a fixed y range is kept and labels its ends", "[plot][chart]") {
  LineChart chart = two_series_chart();
  chart.y = {"speed", "m/s", Range{-1, 3}};
  REQUIRE(y_range(chart).min == -1);
  REQUIRE(y_range(chart).max == 3);
  const auto xml = check_xml(render_svg(chart));
  REQUIRE(xml.ok);
  const auto labels = texts(xml);
  CHECK(contains(labels, "-1.0"));
  CHECK(contains(labels, "3.0"));
  CHECK(contains(labels, "speed [m/s]"));
}

TEST_CASE("non-finite points break a line instead of corrupting the document", "[plot][chart]") {
  LineChart chart;
  Series s;
  s.name = "broken";
  s.points = {{0, 0}, {1, 1}, {2, kNaN}, {3, 1}, {4, 0}, {std::numeric_limits<double>::infinity(), 1},
              {6, 2}};
  chart.series = {s};
  const std::string out = render_svg(chart);
  const auto xml = check_xml(out);
  REQUIRE(xml.ok);
  CHECK(xml.count("polyline") == 2);  // (0..1) and (3..4)
  CHECK(xml.count("circle") == 1);    // the lone point (6, 2)
  CHECK(out.find("nan") == std::string::npos);
  CHECK(out.find("inf") == std::string::npos);
  // The x range comes from the finite points only: 0..6.
  CHECK(x_range(chart).min == Approx(0.0));
  CHECK(x_range(chart).max == Approx(6.0));
}

TEST_CASE("an empty chart still renders its axes", "[plot][chart]") {
  LineChart chart;
  chart.title = "nothing yet";
  const auto xml = check_xml(render_svg(chart));
  REQUIRE(xml.ok);
  CHECK(xml.count("polyline") == 0);
  CHECK(texts(xml).size() >= 5);  // the title and the ticks of the default [0, 1] axes
}

TEST_CASE("huge values stay finite in the document", "[plot][chart]") {
  LineChart chart;
  chart.y.range = Range{0, 1};
  Series spike;
  spike.name = "spike";
  spike.points = {{0, 0}, {1, 1e300}, {2, -1e300}, {3, 0.5}};
  chart.series = {spike};
  const std::string out = render_svg(chart);
  REQUIRE(check_xml(out).ok);
  CHECK(out.find("e+300") == std::string::npos);
  CHECK(out.find("nan") == std::string::npos);
}

TEST_CASE("markers and palette colours", "[plot][chart]") {
  LineChart chart = two_series_chart();
  chart.x_markers = {{20.0, "sector B", "#aa0000"}};
  chart.y_markers = {{0.0, "", "#555555"}};
  const auto xml = check_xml(render_svg(chart));
  REQUIRE(xml.ok);
  CHECK(contains(texts(xml), "sector B"));
  int series_groups = 0;
  for (const auto& e : xml.elements)
    if (e.name == "g" && e.attributes.count("data-series")) {
      CHECK(e.attributes.at("stroke") == palette()[series_groups]);
      ++series_groups;
    }
  CHECK(series_groups == 2);
}

TEST_CASE("a grid of charts has one panel each and unique clip ids", "[plot][chart]") {
  std::vector<LineChart> charts(6, two_series_chart());
  const std::string out = render_svg_grid(charts, 2, {320, 240}, "Fig. 6");
  const auto xml = check_xml(out);
  REQUIRE(xml.ok);
  CHECK(out.find("viewBox=\"0 0 640 752\"") != std::string::npos);  // 3 rows of 240 + 32 title
  int panels = 0;
  for (const auto& e : xml.elements)
    if (e.name == "g" && e.attributes.count("class") && e.attributes.at("class") == "line-chart") ++panels;
  CHECK(panels == 6);
  CHECK(xml.count("clipPath") == 6);
  check_ids(xml, true);
}

TEST_CASE("contours of a plane are straight lines at the right place", "[plot][surface]") {
  Surface s;
  for (int k = 0; k <= 10; ++k) s.xs.push_back(0.1 * k);
  for (int k = 0; k <= 5; ++k) s.ys.push_back(0.2 * k);
  for (double y : s.ys)
    for (double x : s.xs) s.values.push_back(2 * x + 0 * y);
  const auto segments = contour_segments(s, 0.9);  // the line x = 0.45
  CHECK(segments.size() == 5);                     // one per row of cells
  for (const Segment& g : segments) {
    // Linear interpolation of a linear function is exact up to rounding.
    CHECK(g.x1 == Approx(0.45).margin(1e-12));
    CHECK(g.x2 == Approx(0.45).margin(1e-12));
  }
}

TEST_CASE("contours of a paraboloid lie on the circle", "[plot][surface]") {
  Surface s;
  for (int k = 0; k <= 40; ++k) s.xs.push_back(-1 + 0.05 * k);
  s.ys = s.xs;
  for (double y : s.ys)
    for (double x : s.xs) s.values.push_back(x * x + y * y);
  const auto segments = contour_segments(s, 0.5);
  REQUIRE(segments.size() > 40);
  for (const Segment& g : segments) {
    // Interpolating x^2 + y^2 linearly along a cell edge of h = 0.05 errs by at most h^2/4 in
    // value, i.e. (h^2/4) / |grad| = 6.25e-4 / 1.41 = 4.4e-4 in radius: 1e-3 is safe.
    CHECK(std::hypot(g.x1, g.y1) == Approx(std::sqrt(0.5)).margin(1e-3));
    CHECK(std::hypot(g.x2, g.y2) == Approx(std::sqrt(0.5)).margin(1e-3));
  }
}

TEST_CASE("a saddle cell is resolved by its centre value", "[plot][surface]") {
  Surface s;
  s.xs = {0, 1};
  s.ys = {0, 1};
  // corners (0,0) = 1, (1,0) = 0, (0,1) = 0, (1,1) = 1: the two "above" corners are diagonal.
  s.values = {1, 0, 0, 1};
  SECTION("centre above the level: the high corners connect, the low ones are cut off") {
    const auto segments = contour_segments(s, 0.4);  // centre 0.5 >= 0.4
    REQUIRE(segments.size() == 2);
    for (const Segment& g : segments) {
      // Each segment cuts off one low corner, (1, 0) or (0, 1): its midpoint is near that corner.
      const double mx = 0.5 * (g.x1 + g.x2);
      const double my = 0.5 * (g.y1 + g.y2);
      CHECK(((mx > 0.5 && my < 0.5) || (mx < 0.5 && my > 0.5)));
    }
  }
  SECTION("centre below the level: the high corners are cut off") {
    const auto segments = contour_segments(s, 0.6);  // centre 0.5 < 0.6
    REQUIRE(segments.size() == 2);
    for (const Segment& g : segments) {
      const double mx = 0.5 * (g.x1 + g.x2);
      const double my = 0.5 * (g.y1 + g.y2);
      CHECK(((mx < 0.5 && my < 0.5) || (mx > 0.5 && my > 0.5)));
    }
  }
}

TEST_CASE("missing values get no contour", "[plot][surface]") {
  Surface s;
  s.xs = {0, 1, 2};
  s.ys = {0, 1};
  s.values = {0, kNaN, 2, 0, 1, 2};
  CHECK(contour_segments(s, 0.5).empty());  // both cells touch the NaN corner
}

TEST_CASE("a surface plot is a well-formed SVG with cells, contours and a colour bar", "[plot][surface]") {
  Surface s;
  s.title = "yawrate(course, proximityRgt)";
  s.x = {"course", "rad", std::nullopt};
  s.y = {"proximityRgt", "m", std::nullopt};
  s.value = {"yawrate", "rad/s", std::nullopt};
  for (int k = 0; k < 21; ++k) s.xs.push_back(-1.57 + 3.14 * k / 20);
  for (int k = 0; k < 16; ++k) s.ys.push_back(3.0 * k / 15);
  for (double y : s.ys)
    for (double x : s.xs) s.values.push_back(std::tanh(2 * x) * (1 - std::exp(-y)));
  const std::string out = render_svg(s);
  const auto xml = check_xml(out);
  INFO(xml.error);
  REQUIRE(xml.ok);
  CHECK(xml.count("rect") >= 21 * 16 + 64);  // cells + colour-bar steps
  CHECK(xml.count("path") == static_cast<int>(contour_levels(s).size()));
  const auto labels = texts(xml);
  CHECK(contains(labels, "course [rad]"));
  CHECK(contains(labels, "proximityRgt [m]"));
  CHECK(contains(labels, "yawrate [rad/s]"));
  check_ids(xml, false);
}

TEST_CASE("contour levels: nice values strictly inside the value range, or as given", "[plot][surface]") {
  Surface s;
  s.xs = {0, 1};
  s.ys = {0, 1};
  s.values = {-2, 2, -2, 2};
  const auto levels = contour_levels(s);
  REQUIRE_FALSE(levels.empty());
  for (double v : levels) {
    CHECK(v > -2);
    CHECK(v < 2);
  }
  s.contour_levels = {1.0, kNaN, -1.0, 1.0};
  CHECK(contour_levels(s) == std::vector<double>{-1.0, 1.0});
  s.contour_levels.clear();
  s.contour_count = 0;
  CHECK(contour_levels(s).empty());
}

TEST_CASE("malformed surfaces are rejected", "[plot][surface]") {
  Surface s;
  s.xs = {0, 1};
  s.ys = {0, 1};
  s.values = {0, 1, 2};  // needs 4
  CHECK_THROWS_AS(render_svg(s), std::invalid_argument);
  s.values = {0, 1, 2, 3};
  s.xs = {1, 0};  // not increasing
  CHECK_THROWS_AS(render_svg(s), std::invalid_argument);
  s.xs = {0};
  CHECK_THROWS_AS(contour_segments(s, 0.5), std::invalid_argument);
}

TEST_CASE("the colour map runs from dark blue to yellow with rising lightness", "[plot][surface]") {
  CHECK(colormap(0.0) == "#440154");
  CHECK(colormap(1.0) == "#fde725");
  CHECK(colormap(-5.0) == colormap(0.0));
  CHECK(colormap(kNaN) == colormap(0.0));
  CHECK(colormap(7.0) == colormap(1.0));
  const auto luminance = [](const std::string& hex) {
    const auto channel = [&](int k) { return std::stoi(hex.substr(1 + 2 * k, 2), nullptr, 16) / 255.0; };
    return 0.2126 * channel(0) + 0.7152 * channel(1) + 0.0722 * channel(2);
  };
  double previous = -1;
  for (int k = 0; k <= 20; ++k) {
    const double l = luminance(colormap(k / 20.0));
    CHECK(l > previous);
    previous = l;
  }
}

TEST_CASE("svg_number and xml_escape keep documents valid", "[plot][svg]") {
  CHECK(svg_number(kNaN) == "0");
  CHECK(svg_number(std::numeric_limits<double>::infinity()) == "0");
  CHECK(svg_number(-0.0) == "0");
  CHECK(svg_number(0.25) == "0.25");
  // Valid UTF-8 passes through, malformed bytes become U+FFFD, control characters vanish.
  CHECK(xml_escape("\xC2\xB0 and \xCE\xBC") == "\xC2\xB0 and \xCE\xBC");
  CHECK(xml_escape("a\xFF"
                   "b") ==
        "a\xEF\xBF\xBD"
        "b");
  CHECK(xml_escape("a\x01"
                   "b\tc") == "ab\tc");
  CHECK(xml_escape("\xED\xA0\x80") == "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // a UTF-16 surrogate
  SvgDocument svg(10, 10);
  svg.open("g", {{"class", "x\"y"}});
  svg.element("text", {{"x", "1"}}, "1 < 2 \xFF");
  // left open on purpose: str() closes it
  const auto xml = check_xml(svg.str());
  INFO(xml.error);
  CHECK(xml.ok);
}

TEST_CASE("a surface's subtitle is drawn under the title, below which the plot area starts",
          "[plot][surface]") {
  Surface s;
  s.title = "yawrate over course and proximityRgt";
  s.xs = {0, 1};
  s.ys = {0, 1};
  s.values = {0, 1, 2, 3};
  const auto plain = check_xml(render_svg(s));
  s.subtitle = "proximityFwd = 3, motion = 1 & more";
  const auto with = check_xml(render_svg(s));
  INFO(with.error);
  REQUIRE(with.ok);
  CHECK(contains(texts(with), "proximityFwd = 3, motion = 1 &amp; more"));  // escaped
  CHECK_FALSE(contains(texts(plain), "proximityFwd = 3, motion = 1 &amp; more"));
  // The first cell (the plot area's top edge is the highest cell's top) moves down by the
  // subtitle's line.
  const auto top_of_cells = [](const fuzzynav::test::XmlCheck& xml) {
    double top = 1e9;
    for (const auto& e : xml.elements)
      if (e.name == "rect" && e.attributes.count("fill") && e.attributes.at("fill").rfind("#", 0) == 0 &&
          e.attributes.count("y") && e.attributes.at("fill") != "#bbbbbb")
        top = std::min(top, std::stod(e.attributes.at("y")));
    return top;
  };
  CHECK(top_of_cells(with) > top_of_cells(plain) + 10);
}

TEST_CASE("log ticks: decades, with 2 and 5 between them on short ranges", "[plot][ticks][log]") {
  // 0.01 .. 1: two decades, so 1-2-5 steps.
  const Ticks short_range = log_ticks(-2.0, 0.0);
  CHECK(short_range.labels == std::vector<std::string>{"0.01", "0.02", "0.05", "0.1", "0.2", "0.5", "1"});
  REQUIRE(short_range.values.size() == short_range.labels.size());
  CHECK(short_range.values[2] == Approx(std::log10(0.05)));
  // 1 .. 1e6: decades only.
  CHECK(log_ticks(0.0, 6.0).labels ==
        std::vector<std::string>{"1", "10", "100", "1000", "10000", "100000", "1e+06"});
  // Inside one decade: the 1-2-5 values it holds.
  CHECK(log_ticks(std::log10(1.5), std::log10(9.0)).labels == std::vector<std::string>{"2", "5"});
  CHECK(log_ticks(1.0, 1.0).values.empty());
}

TEST_CASE("a log x axis places values by their logarithm and drops x <= 0", "[plot][chart][log]") {
  LineChart chart;
  chart.x = {"factor", "", std::nullopt};
  chart.x.log = true;
  chart.y = {"trip", "s", std::nullopt};
  Series s;
  s.name = "kinematic";
  s.points = {{0.01, 50.0}, {0.1, 47.0}, {1.0, 45.0}, {0.0, 10.0}, {-1.0, 10.0}};
  chart.series.push_back(s);
  const std::string out = render_svg(chart, {600, 400});
  const auto xml = check_xml(out);
  INFO(xml.error);
  REQUIRE(xml.ok);
  const auto labels = texts(xml);
  for (const char* tick : {"0.01", "0.1", "1"}) CHECK(contains(labels, tick));
  // One polyline through the three positive points, evenly spaced (a decade apart each).
  REQUIRE(xml.count("polyline") == 1);
  const auto line = std::find_if(xml.elements.begin(), xml.elements.end(),
                                 [](const auto& e) { return e.name == "polyline"; });
  std::vector<double> xs;
  std::istringstream points(line->attributes.at("points"));
  for (std::string pair; points >> pair;) xs.push_back(std::stod(pair.substr(0, pair.find(','))));
  REQUIRE(xs.size() == 3);
  CHECK(xs[1] - xs[0] == Approx(xs[2] - xs[1]).epsilon(1e-3));
}

TEST_CASE("a bar chart draws a bar per category and series, none for NaN", "[plot][chart][bars]") {
  BarChart chart;
  chart.title = "Success rate by difficulty";
  chart.category_label = "difficulty";
  chart.categories = {"easy", "medium", "hard"};
  chart.y = {"success rate", "", Range{0.0, 1.0}};
  chart.value_decimals = 2;
  chart.series.push_back({"kinematic mu 0.75", "#d62728", {0.9, 0.5, 0.0}});
  chart.series.push_back({"dynamic mu 0.75", "#1f77b4", {0.8, kNaN, 0.25}});
  const std::string out = render_svg(chart, {640, 360});
  const auto xml = check_xml(out);
  INFO(xml.error);
  REQUIRE(xml.ok);
  // Rects: the background, 5 bars (one NaN), 2 legend swatches; the plot frame.
  int bars = 0;
  std::vector<double> heights;
  for (const auto& e : xml.elements)
    if (e.name == "rect" && e.attributes.count("width") && !e.attributes.count("stroke") &&
        !e.attributes.count("fill") && e.attributes.count("height")) {
      ++bars;
      heights.push_back(std::stod(e.attributes.at("height")));
    }
  CHECK(bars == 5);
  // Heights in proportion to the values: 0.9 and 0.5 of the same axis.
  REQUIRE(heights.size() == 5);
  CHECK(heights[1] / heights[0] == Approx(0.5 / 0.9).epsilon(1e-3));
  CHECK(heights[2] == Approx(0.0).margin(1e-9));
  const auto labels = texts(xml);
  for (const char* text : {"easy", "medium", "hard", "difficulty", "kinematic mu 0.75", "0.90", "0.25"})
    CHECK(contains(labels, text));
  // Categories, not numbers: no tick "1" / "2" / "3" on the x axis.
  CHECK_FALSE(contains(labels, "3"));
}
