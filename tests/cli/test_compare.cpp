// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav compare: the side-by-side table, comparison.json, the self-contained report, and
// that report rendered by headless Chromium (scripts/install-deps installs it).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;

namespace {
const std::string kSBend = "scenarios/paper_s_bend_low_mu.json";

std::filesystem::path fresh_directory(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("fuzzynav_test_compare_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// The compare output of the S-bend in a directory of its own (ctest runs test cases in
// parallel processes).
std::filesystem::path compared(const std::string& name) {
  const auto d = fresh_directory(name);
  const auto r = run_fuzzynav({"compare", kSBend, "--out", d.string()});
  if (r.exit_code != 0) FAIL("compare failed: " << r.err);
  return d;
}
}  // namespace

TEST_CASE("compare prints the side-by-side table and writes comparison.json and the runs", "[cli][compare]") {
  const auto dir = fresh_directory("table");
  const auto r = run_fuzzynav({"compare", kSBend, "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("kinematic") != std::string::npos);
  CHECK(r.out.find("dynamic") != std::string::npos);
  for (const char* metric :
       {"trip_time_s", "rms_jerk", "rms_yaw_accel", "rms_center_deviation_m", "energy_j"})
    CHECK(r.out.find(metric) != std::string::npos);
  // The paper's result for this scenario (its metadata "paper_result"), not the labyrinth's trip
  // times, which were printed for every scenario before.
  CHECK(r.out.find("paper (Sec. 5, Fig. 9-10)") != std::string::npos);
  CHECK(r.out.find("46 s") == std::string::npos);
  CHECK(r.out.find((dir / "report.html").string()) != std::string::npos);
  const std::string json = read(dir / "comparison.json");
  CHECK(json.find("\"kinematic\": {") != std::string::npos);
  CHECK(json.find("\"dynamic\": {") != std::string::npos);
  CHECK(count(json, "\"reached_goal\": true") == 2);
  CHECK(json.find("\"controller\": \"kinematic\"") < json.find("\"controller\": \"dynamic\""));
  for (const char* run : {"kinematic", "dynamic"}) {
    CHECK(std::filesystem::exists(dir / run / "metrics.json"));
    CHECK(std::filesystem::exists(dir / run / "trace.csv"));
    CHECK(std::filesystem::exists(dir / run / "scenario.json"));
  }
}

TEST_CASE("compare prints no paper figures for a scenario without them", "[cli][compare]") {
  const auto dir = fresh_directory("no_paper");
  const auto r = run_fuzzynav({"compare", "scenarios/friction_patch.json", "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("paper (") == std::string::npos);
  CHECK(r.out.find((dir / "report.html").string()) != std::string::npos);
}

TEST_CASE("compare --json prints comparison.json", "[cli][compare]") {
  const auto dir = fresh_directory("json");
  const auto r = run_fuzzynav({"compare", kSBend, "--mu", "0.75", "--json", "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out == read(dir / "comparison.json"));
  CHECK(r.out.rfind("{", 0) == 0);
  CHECK(read(dir / "kinematic" / "scenario.json").find("\"mu\": 0.75") != std::string::npos);
}

TEST_CASE("compare: bad flags exit 2 and write nothing", "[cli][compare]") {
  const auto dir = fresh_directory("bad");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"compare", kSBend, "--mu", "5", "--out", dir.string()},
        std::vector<std::string>{"compare", kSBend, "--engine", "x", "--out", dir.string()},
        std::vector<std::string>{"compare", kSBend, "--mu", "2.5", "--out", dir.string()},
        std::vector<std::string>{"compare", kSBend, "--integrator", "euler", "-o", dir.string()},
        std::vector<std::string>{"compare", kSBend}}) {
    const auto r = run_fuzzynav(args);
    CHECK(r.exit_code == 2);
    CHECK_FALSE(std::filesystem::exists(dir));
  }
}

TEST_CASE("report.html is one self-contained file with the figures of the paper", "[cli][compare]") {
  const std::string html = read(compared("self_contained") / "report.html");
  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(count(html, "<svg") >= 5);  // two maps; speed and yaw rate; wheel speeds; slip
  for (const char* heading : {"Wheel traces (paper Fig. 7 and 9)", "Speed and yaw rate (paper Fig. 8)",
                              "Wheel angular speeds (paper Fig. 10)", "Metrics"})
    CHECK(html.find(heading) != std::string::npos);
  // Nothing is fetched: no scripts, no external resources (the SVG namespace is a name, not a
  // request).
  for (const char* external : {"<script", "<link", "<img", " src=", "https://", "href=\"http", "@import"})
    CHECK(html.find(external) == std::string::npos);
  CHECK(count(html, "url(") == count(html, "url(#"));  // only references inside the document
  std::string rest = html;
  for (std::size_t at; (at = rest.find("http://www.w3.org/2000/svg")) != std::string::npos;)
    rest.erase(at, 26);
  CHECK(rest.find("http://") == std::string::npos);
}

TEST_CASE("report.html renders in headless Chromium with its SVG figures", "[cli][compare][chromium]") {
  const auto dir = compared("chromium");
  const auto report = dir / "report.html";
  const auto profile = fresh_directory("chromium_profile");
  const auto dom = dir / "dom.html";
  std::filesystem::create_directories(profile);
  // The flags keep Chromium off the network (refused on a closed machine) and out of the user's
  // profile; `timeout` bounds a hung browser.
  const std::string command =
      "timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync --user-data-dir=" +
      profile.string() + " --dump-dom file://" + report.string() + " > " + dom.string() + " 2>/dev/null";
  const int status = std::system(command.c_str());
  INFO("command: " << command);
  INFO("Chromium is installed by scripts/install-deps (apt-get install chromium)");
  REQUIRE(status == 0);
  const std::string rendered = read(dom);
  // The rendered DOM holds the figures as SVG elements with their drawn content.
  CHECK(count(rendered, "<svg") >= 5);
  CHECK(count(rendered, "class=\"trace\"") >= 4);  // left and right wheel traces of both runs
  CHECK(count(rendered, "class=\"wall\"") >= 2);
  CHECK(rendered.find("Wheel angular speeds (paper Fig. 10)") != std::string::npos);
  CHECK(rendered.find("<table>") != std::string::npos);
  std::filesystem::remove_all(profile);
}
