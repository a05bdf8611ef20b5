// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav plot mf / plot surface, run as a user runs it: well-formed SVG with axes, ticks,
// labels and legends, errors with did-you-mean, no partial files, and (when Chromium is
// installed) the plots open in a browser.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../report/xml_check.hpp"
#include "run.hpp"

using fuzzynav::test::check_xml;
using fuzzynav::test::run_fuzzynav;
using fuzzynav::test::XmlCheck;
namespace fs = std::filesystem;

namespace {

// A fresh directory for one test's files, removed afterwards.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("fuzzynav_test_plot_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> texts(const XmlCheck& xml) {
  std::vector<std::string> out;
  for (const auto& e : xml.elements)
    if (e.name == "text") out.push_back(e.text);
  return out;
}

bool has_text(const XmlCheck& xml, const std::string& text) {
  for (const std::string& t : texts(xml))
    if (t == text) return true;
  return false;
}

// The names of the plotted series (the groups the line charts tag with data-series), in order.
std::vector<std::string> series(const XmlCheck& xml) {
  std::vector<std::string> out;
  for (const auto& e : xml.elements)
    if (e.name == "g" && e.attributes.count("data-series")) out.push_back(e.attributes.at("data-series"));
  return out;
}

// The points of each polyline, in document order.
std::vector<std::vector<std::pair<double, double>>> polylines(const XmlCheck& xml) {
  std::vector<std::vector<std::pair<double, double>>> out;
  for (const auto& e : xml.elements) {
    if (e.name != "polyline") continue;
    out.emplace_back();
    std::istringstream points(e.attributes.at("points"));
    std::string pair;
    while (points >> pair) {
      const auto comma = pair.find(',');
      out.back().emplace_back(std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1)));
    }
  }
  return out;
}

std::size_t highest_point(const std::vector<std::pair<double, double>>& line) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < line.size(); ++k)
    if (line[k].second < line[best].second) best = k;  // SVG y grows downwards
  return best;
}

const std::vector<std::string> kTerms = {"RIGHT",      "STRAIGHT", "LEFT",     "NEAR",    "FAR",
                                         "NEAR",       "NEAR",     "NEAR",     "FORWARD", "NEGATIVE",
                                         "ZERO",       "LOW",      "NOTHIGH",  "HIGH",    "TURNRIGHT",
                                         "SHIFTRIGHT", "NOTURN",   "SHIFTLFT", "TURNLEFT"};

// Chromium's headless --dump-dom of a file, or empty when Chromium is not installed.
std::string chromium_dom(const std::string& file, const TempDir& dir) {
  std::string chromium;
  for (const char* candidate : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(candidate)) chromium = candidate;
  if (chromium.empty()) return {};
  const std::string profile = dir.file("chromium-profile");
  const std::string out = dir.file("dom.html");
  // The flags that work on a closed network: no sandbox (root), no GPU, no background
  // networking, updates or sync, a fresh profile. `timeout` guards against a hang.
  const std::string command = "timeout 120 " + chromium +
                              " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                              " --disable-background-networking --disable-component-update --disable-sync"
                              " --user-data-dir=" +
                              profile + " --dump-dom file://" + file + " > " + out + " 2> /dev/null";
  if (std::system(command.c_str()) != 0) return "chromium failed: " + command;
  return read(out);
}

}  // namespace

TEST_CASE("plot mf: every term of every variable, one panel each, as well-formed SVG", "[cli][plot]") {
  const TempDir dir("mf");
  const std::string svg = dir.file("mf.svg");
  const auto r = run_fuzzynav({"plot", "mf", "tests/cli/data/rodic_mester_frozen.fll", "-o", svg});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.out == svg + ": membership functions of 8 variables\n");
  const XmlCheck xml = check_xml(read(svg));
  INFO(xml.error);
  REQUIRE(xml.ok);
  CHECK(xml.root == "svg");
  CHECK(series(xml) == kTerms);
  CHECK(xml.count("polyline") == static_cast<int>(kTerms.size()));
  for (const char* title : {"course (input)", "proximityFwd (input)", "motion (input)", "speed (output)",
                            "yawrate (output)", "Membership functions of rodic_mester"})
    CHECK(has_text(xml, title));
  // Axis titles with the units from the descriptions, tick labels, legend entries.
  for (const char* label : {"course [rad]", "proximityFwd [m]", "motion [m/s]", "speed [m/s]",
                            "yawrate [rad/s]", "membership", "-1.5", "0.5", "1.0", "STRAIGHT", "TURNLEFT"})
    CHECK(has_text(xml, label));
}

TEST_CASE("plot mf: named variables only, and the curves peak where the terms do", "[cli][plot]") {
  const TempDir dir("mf_course");
  const std::string svg = dir.file("course.svg");
  const auto r = run_fuzzynav({"plot", "mf", "tests/cli/data/rodic_mester_frozen.fll", "course", "-o", svg});
  CHECK(r.exit_code == 0);
  const XmlCheck xml = check_xml(read(svg));
  REQUIRE(xml.ok);
  CHECK(series(xml) == std::vector<std::string>{"RIGHT", "STRAIGHT", "LEFT"});
  const auto lines = polylines(xml);
  REQUIRE(lines.size() == 3);
  // 401 samples over [-1.57, 1.57]: RIGHT peaks at the left end, STRAIGHT (mean 0) at sample
  // 200, LEFT at the right end.
  REQUIRE(lines[1].size() == 401);
  CHECK(highest_point(lines[0]) == 0);
  CHECK(highest_point(lines[1]) == 200);
  CHECK(highest_point(lines[2]) == 400);
  CHECK_FALSE(has_text(xml, "motion (input)"));

  const auto two = run_fuzzynav(
      {"plot", "mf", "tests/cli/data/rodic_mester_frozen.json", "proximityFwd", "yawrate", "-o", svg});
  CHECK(two.exit_code == 0);
  const XmlCheck both = check_xml(read(svg));
  REQUIRE(both.ok);
  CHECK(series(both) ==
        std::vector<std::string>{"NEAR", "FAR", "TURNRIGHT", "SHIFTRIGHT", "NOTURN", "SHIFTLFT", "TURNLEFT"});
}

TEST_CASE("plot surface: a colour map with contours, a colour bar and the held inputs", "[cli][plot]") {
  const TempDir dir("surface");
  const std::string svg = dir.file("surface.svg");
  const auto r =
      run_fuzzynav({"plot", "surface", "tests/cli/data/rodic_mester_frozen.fll", "course", "proximityRgt",
                    "yawrate", "--fix", "proximityFwd=3", "--fix", "motion=1", "--grid", "21", "-o", svg});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  const XmlCheck xml = check_xml(read(svg));
  INFO(xml.error);
  REQUIRE(xml.ok);
  CHECK(has_text(xml, "yawrate over course and proximityRgt"));
  // Inputs not fixed sit at their range midpoints.
  CHECK(has_text(xml, "proximityFwd = 3, proximityBck = 1.5, proximityLft = 1.5, motion = 1"));
  CHECK(has_text(xml, "course [rad]"));
  CHECK(has_text(xml, "proximityRgt [m]"));
  CHECK(has_text(xml, "yawrate [rad/s]"));  // the colour bar's label
  CHECK(xml.count("rect") >= 21 * 21);      // one cell per grid point (plus the colour bar)
  CHECK(xml.count("path") >= 3);            // contour lines
  CHECK(r.out.find("(21 x 21 points; ") != std::string::npos);
}

TEST_CASE("plot: unknown names exit 1 with a did-you-mean, usage errors exit 2, and nothing is written",
          "[cli][plot]") {
  const TempDir dir("errors");
  const std::string svg = dir.file("out.svg");
  std::ofstream(svg) << "previous";
  const std::string rb = "tests/cli/data/rodic_mester_frozen.fll";
  struct Bad {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Bad> bad = {
      {{"plot", "mf", rb, "cours", "-o", svg}, "unknown variable 'cours'; did you mean 'course'?"},
      {{"plot", "surface", rb, "course", "proximtyRgt", "yawrate", "-o", svg},
       "unknown input 'proximtyRgt'; did you mean 'proximityRgt'?"},
      {{"plot", "surface", rb, "course", "proximityRgt", "yawrat", "-o", svg},
       "unknown output 'yawrat'; did you mean 'yawrate'?"},
      {{"plot", "surface", rb, "course", "proximityRgt", "yawrate", "--fix", "moton=1", "-o", svg},
       "unknown input 'moton'; did you mean 'motion'?"},
  };
  for (const Bad& b : bad) {
    const auto r = run_fuzzynav(b.args);
    INFO(b.message << "\n" << r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.err.rfind("fuzzynav plot: error: " + b.message, 0) == 0);
    CHECK(read(svg) == "previous");  // the existing file is untouched
  }
  // What the command line gets wrong by itself is a usage error (exit 2), as in every command;
  // the names above depend on the rulebase (exit 1).
  const std::vector<Bad> usage = {
      {{"plot", "surface", rb, "course", "course", "yawrate", "-o", svg}, "IN1 and IN2 are the same input"},
      {{"plot", "surface", rb, "course", "proximityRgt", "yawrate", "--fix", "course=1", "-o", svg},
       "--fix course: 'course' is an axis of the surface"},
      {{"plot", "surface", rb, "course", "proximityRgt", "yawrate", "--fix", "motion=fast", "-o", svg},
       "--fix motion: 'fast' is not a number"},
      {{"plot", "surface", rb, "course", "proximityRgt", "yawrate", "--fix", "motion=1", "--fix", "motion=2",
        "-o", svg},
       "--fix motion is given twice"},
      {{"plot", "surface", rb, "course", "proximityRgt", "yawrate", "--grid", "-5", "-o", svg}, ""},
  };
  for (const Bad& b : usage) {
    const auto r = run_fuzzynav(b.args);
    INFO(b.message << "\n" << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.rfind("fuzzynav plot surface: error: " + b.message, 0) == 0);
    CHECK(r.err.find("see fuzzynav plot surface --help") != std::string::npos);
    CHECK(read(svg) == "previous");
  }
  CHECK(run_fuzzynav({"plot", "mf", rb, "-o", dir.file("no/such/dir/out.svg")}).exit_code == 1);
  CHECK(
      run_fuzzynav({"plot", "surface", rb, "course", "proximityRgt", "yawrate", "--fix", "motion", "-o", svg})
          .exit_code == 2);
  CHECK(run_fuzzynav({"plot", "mf", rb}).exit_code == 2);       // no -o
  CHECK(run_fuzzynav({"plot", rb, "-o", svg}).exit_code == 2);  // no mf / surface
  CHECK(run_fuzzynav({"plot", "mf", "no/such/file.fll", "-o", svg}).exit_code == 1);
  CHECK(read(svg) == "previous");
}

TEST_CASE("plot: the SVGs open in Chromium (when it is installed)", "[cli][plot][chromium]") {
  const TempDir dir("chromium");
  const std::string mf = dir.file("mf.svg");
  const std::string surface = dir.file("surface.svg");
  REQUIRE(run_fuzzynav({"plot", "mf", "tests/cli/data/rodic_mester_frozen.fll", "-o", mf}).exit_code == 0);
  REQUIRE(run_fuzzynav({"plot", "surface", "tests/cli/data/rodic_mester_frozen.fll", "proximityFwd", "motion",
                        "speed", "-o", surface})
              .exit_code == 0);
  for (const std::string& file : {mf, surface}) {
    const std::string dom = chromium_dom(file, dir);
    if (dom.empty()) {
      WARN("chromium is not installed: the SVGs were only checked for well-formed XML");
      return;
    }
    INFO(file << "\n" << dom.substr(0, 400));
    // Chromium shows a malformed XML document as a page with a <parsererror> element.
    CHECK(dom.find("parsererror") == std::string::npos);
    CHECK(dom.find("<svg") != std::string::npos);
    CHECK(dom.find(file == mf ? "STRAIGHT" : "speed over proximityFwd and motion") != std::string::npos);
  }
  // The check detects a broken document.
  const std::string broken = dir.file("broken.svg");
  std::ofstream(broken) << "<svg xmlns=\"http://www.w3.org/2000/svg\"><text>unclosed</svg>";
  CHECK(chromium_dom(broken, dir).find("parsererror") != std::string::npos);
}
