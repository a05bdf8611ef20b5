// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "markup_check.hpp"
#include "report/html_report.hpp"
#include "report/map.hpp"
#include "report/plot.hpp"

using namespace fuzzynav;

TEST_CASE("metrics line up side by side, missing ones as '-'", "[report][table]") {
  const std::vector<report::MetricColumn> columns{
      {"kinematic", {{"trip_time_s", "46.0"}, {"collisions", "2"}}},
      {"dynamic", {{"trip_time_s", "39.0"}, {"energy_j", "120.5"}}}};
  const report::Table table = report::side_by_side(columns);
  REQUIRE(table.header == std::vector<std::string>{"metric", "kinematic", "dynamic"});
  REQUIRE(table.rows.size() == 3);
  CHECK(table.rows[0] == std::vector<std::string>{"trip_time_s", "46.0", "39.0"});
  CHECK(table.rows[1] == std::vector<std::string>{"collisions", "2", "-"});
  CHECK(table.rows[2] == std::vector<std::string>{"energy_j", "-", "120.5"});

  CHECK(report::format_text_table(table) ==
        "metric       kinematic  dynamic\n"
        "-------------------------------\n"
        "trip_time_s       46.0     39.0\n"
        "collisions           2        -\n"
        "energy_j             -    120.5\n");
}

TEST_CASE("numbers for tables", "[report][table]") {
  CHECK(report::format_number(1.23456, 2) == "1.23");
  CHECK(report::format_number(-0.5, 0) == "-0");
  CHECK(report::format_number(NAN) == "-");
  CHECK(report::format_number(INFINITY) == "inf");
  CHECK(report::format_number(-INFINITY) == "-inf");
}

TEST_CASE("the HTML report is one self-contained, well-formed document", "[report][html]") {
  report::HtmlReport html("Compare <kinematic> & dynamic");
  html.add_heading("Map");
  sim::Scenario s;
  s.walls.push_back({{{0, 0}, {4, 0}, {4, 3}}, false});
  s.target = {3, 1};
  const std::string map = report::map_svg(s);
  html.add_figure(map, "Wheel traces (Fig. 7)");
  const std::vector<std::pair<std::string, std::string>> row{{map, "kinematic"}, {map, "dynamic"}};
  html.add_figure_row(row);
  html.add_heading("Metrics", 3);
  html.add_table(report::side_by_side(std::vector<report::MetricColumn>{{"a", {{"x", "1 < 2"}}}}),
                 "caption & more");
  const std::vector<std::pair<std::string, std::string>> facts{
      {"scenario", "scenarios/paper_labyrinth.json"}};
  html.add_facts(facts);
  html.add_paragraph("Paths & \"quotes\"");
  const std::string text = html.str();
  INFO(test::markup_problem(text));
  CHECK(test::markup_problem(text).empty());
  CHECK(text.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(text.find("<title>Compare &lt;kinematic&gt; &amp; dynamic</title>") != std::string::npos);
  CHECK(text.find("<td class=\"num\">1 &lt; 2</td>") != std::string::npos);
  CHECK(text.find("<svg ") != std::string::npos);
  // Self-contained: no script, no stylesheet link, no external resource of any kind; the only
  // URL is the SVG namespace name, which a browser never fetches.
  CHECK(text.find("<script") == std::string::npos);
  CHECK(text.find("<link") == std::string::npos);
  CHECK(text.find("src=") == std::string::npos);
  CHECK(text.find("href") == std::string::npos);
  std::string without_namespace = text;
  for (std::size_t at; (at = without_namespace.find("http://www.w3.org/2000/svg")) != std::string::npos;)
    without_namespace.erase(at, 26);
  CHECK(without_namespace.find("http") == std::string::npos);
  CHECK(without_namespace.find("url(") == std::string::npos);
}

TEST_CASE("the markup check itself catches malformed documents", "[report][html]") {
  CHECK_FALSE(test::markup_problem("<a><b></a></b>").empty());
  CHECK_FALSE(test::markup_problem("<a x=1></a>").empty());
  CHECK_FALSE(test::markup_problem("<p>fish & chips</p>").empty());
  CHECK_FALSE(test::markup_problem("<div>").empty());
  CHECK(test::markup_problem("<!DOCTYPE html><html><meta charset=\"utf-8\"><p>a &amp; b</p><br/></html>")
            .empty());
}

// Each chart's SVG numbers its clip paths from 0; inline in one page they share one id space.
// Before the prefixing, the second chart's url(#clip0) resolved to the first chart's clip
// rectangle (seen: curves of compare's "Wheel angular speeds" and "Slip" panels cut off).
TEST_CASE("charts in one page have unique ids, each reference resolves inside its own figure",
          "[report][html]") {
  report::LineChart narrow, wide;
  narrow.x.label = wide.x.label = "t (s)";
  narrow.y.label = wide.y.label = "v";
  narrow.series.push_back({"a", {{0, 0}, {1, 1}}, "#1f77b4"});
  wide.series.push_back({"b", {{0, 0}, {100, 50}}, "#d62728"});
  const std::string first = report::render_svg(narrow), second = report::render_svg(wide);
  REQUIRE(first.find("id=\"clip0\"") != std::string::npos);  // the clash the page must avoid
  REQUIRE(second.find("id=\"clip0\"") != std::string::npos);
  report::HtmlReport html("charts");
  html.add_figure(first, "first");
  const std::vector<std::pair<std::string, std::string>> row{{second, "second"}, {first, "third"}};
  html.add_figure_row(row);
  const std::string text = html.str();
  CHECK(test::markup_problem(text).empty());

  std::vector<std::string> figures;
  for (std::size_t at = 0; (at = text.find("<figure>", at)) != std::string::npos; ++at)
    figures.push_back(text.substr(at, text.find("</figure>", at) - at));
  REQUIRE(figures.size() == 3);
  std::set<std::string> all_ids;
  std::size_t id_count = 0;
  for (const std::string& figure : figures) {
    std::set<std::string> ids;
    for (std::size_t at = 0; (at = figure.find(" id=\"", at)) != std::string::npos; ++at) {
      const std::size_t start = at + 5;
      ids.insert(figure.substr(start, figure.find('"', start) - start));
      ++id_count;
    }
    std::size_t references = 0;
    for (std::size_t at = 0; (at = figure.find("url(#", at)) != std::string::npos; ++at, ++references) {
      const std::size_t start = at + 5;
      const std::string id = figure.substr(start, figure.find(')', start) - start);
      INFO(id);
      CHECK(ids.count(id) == 1);
    }
    CHECK(references > 0);
    all_ids.insert(ids.begin(), ids.end());
  }
  CHECK(all_ids.size() == id_count);  // no id twice in the page
}
