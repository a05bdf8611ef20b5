// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <filesystem>

#include "markup_check.hpp"
#include "report/map.hpp"

using namespace fuzzynav;
using Catch::Detail::Approx;

namespace {
std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}
sim::Scenario box_world() {
  sim::Scenario s;
  s.walls.push_back({{{0, 0}, {10, 0}, {10, 5}, {0, 5}}, true});
  s.start = {1, 1, 0};
  s.target = {9, 4};
  return s;
}
sim::Scenario shipped(const char* name) {
  const auto load = sim::load_scenario(std::filesystem::path(FUZZYNAV_SOURCE_DIR) / "scenarios" / name);
  REQUIRE(load.scenario);
  return *load.scenario;
}
}  // namespace

TEST_CASE("the map of the paper labyrinth draws every wall and obstacle", "[report][map]") {
  const sim::Scenario s = shipped("paper_labyrinth.json");
  report::MapTrace left{"dynamic, left wheel", "#1f77b4", {{1, 1.2}, {5, 1.2}, {10, 1.1}}};
  report::MapTrace right{"dynamic, right wheel", "#1f77b4", {{1, 0.8}, {5, 0.8}, {10, 0.7}}, 1.5, true};
  const std::vector<report::MapTrace> traces{left, right};
  report::MapOptions options;
  options.title = "Paper labyrinth";
  const std::vector<report::MapMarker> markers{{{6, 1.2}, "collision"}};
  const std::string svg = report::map_svg(s, traces, options, markers);
  INFO(svg.substr(0, 400));
  CHECK(test::markup_problem(svg).empty());
  CHECK(svg.rfind("<svg ", 0) == 0);
  CHECK(count(svg, "class=\"wall\"") == s.walls.size());
  CHECK(count(svg, "class=\"obstacle\"") == s.obstacles.size());
  CHECK(count(svg, "class=\"trace\"") == 2);
  CHECK(count(svg, "stroke-dasharray=\"6 3\"") == 2);  // the dashed trace and its legend entry
  CHECK(count(svg, "class=\"marker\"") == 1);
  CHECK(svg.find("dynamic, left wheel") != std::string::npos);
  CHECK(svg.find("Paper labyrinth") != std::string::npos);
  CHECK(svg.find("class=\"goal\"") != std::string::npos);
  CHECK(svg.find("href") == std::string::npos);  // nothing external
}

TEST_CASE("world coordinates map to pixels with north up", "[report][map]") {
  // Walls 10 m x 5 m plus a 0.5 m margin: 11 m x 6 m. Scale = min(1100 / 11, (720 - 28) / 6)
  // = 100 px/m (no title, no legend; 28 px for the scale bar).
  report::MapOptions options;
  options.max_width_px = 1100;
  options.max_height_px = 720;
  const std::vector<report::MapTrace> traces{{"", "red", {{0, 5}, {10, 0}}}};
  const std::string svg = report::map_svg(box_world(), traces, options);
  CHECK(svg.find("width=\"1100\" height=\"628\"") != std::string::npos);  // 6 m x 100 + 28
  // (0, 5): x = (0 + 0.5) * 100, y = (5.5 - 5) * 100; (10, 0): x = 1050, y = 550.
  CHECK(svg.find("points=\"50.00,50.00 1050.00,550.00\"") != std::string::npos);
}

TEST_CASE("zones are drawn with their ground, bad trace points are skipped, text is escaped",
          "[report][map]") {
  const sim::Scenario s = shipped("friction_patch.json");
  const std::vector<report::MapTrace> traces{
      {"a <b> & c", "green", {{1, 1}, {NAN, 1}, {2, INFINITY}, {3, 1}}}};
  const std::string svg = report::map_svg(s, traces);
  CHECK(test::markup_problem(svg).empty());
  CHECK(count(svg, "class=\"zone\"") == 1);
  CHECK(svg.find(">wet patch</text>") != std::string::npos);
  CHECK(svg.find(">mu 0.30</text>") != std::string::npos);
  CHECK(svg.find("a &lt;b&gt; &amp; c") != std::string::npos);
  CHECK(svg.find("nan") == std::string::npos);
  CHECK(svg.find("inf") == std::string::npos);

  report::MapOptions no_zones;
  no_zones.show_zones = false;
  CHECK(count(report::map_svg(s, {}, no_zones), "class=\"zone\"") == 0);
}

TEST_CASE("a map of an empty world is still a valid document", "[report][map]") {
  sim::Scenario empty;
  const std::string svg = report::map_svg(empty);
  CHECK(test::markup_problem(svg).empty());
  CHECK(svg.find("class=\"goal\"") != std::string::npos);
}

TEST_CASE("wheel traces sit half a track either side of the axle", "[report][map]") {
  // Exact arithmetic apart from cos/sin of pi/2 (1e-12 absorbs their rounding).
  const std::vector<sim::Pose2> poses{{0, 0, 0}, {1, 2, std::numbers::pi / 2}};
  const report::WheelTraces t = report::wheel_traces(poses, 0.36, 0.1);
  REQUIRE(t.left.size() == 2);
  CHECK(t.left[0].x == Approx(0.1).margin(1e-12));
  CHECK(t.left[0].y == Approx(0.18).margin(1e-12));
  CHECK(t.right[0].y == Approx(-0.18).margin(1e-12));
  // Facing +y, the left wheel is towards -x and the axle 0.1 m further along +y.
  CHECK(t.left[1].x == Approx(1 - 0.18).margin(1e-12));
  CHECK(t.left[1].y == Approx(2.1).margin(1e-12));
  CHECK(t.right[1].x == Approx(1 + 0.18).margin(1e-12));
}
