// SPDX-License-Identifier: GPL-3.0-or-later
// What the reports draw of a navigator with layers (issue 14, item 5; docs/navigation.md, "What
// the reports draw"): `run` writes map.json and a report.html whose map has the occupied cells,
// the last planned path and the sub-goal trail; `compare` and the worst-world maps of `bench`
// draw them too; a navigator without a map (the paper's) writes no map.json and draws none.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "run.hpp"

using fuzzynav::test::fresh_directory;
using fuzzynav::test::run_fuzzynav;
namespace fs = std::filesystem;

namespace {

const std::string kUTrap = "tests/nav/data/u_trap.json";
const std::string kPlanned = "scenarios/navigators/planned.json";

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// The squares of every map-cells layer in the document ("M" starts each square).
std::size_t drawn_cells(const std::string& html) {
  std::size_t n = 0;
  const std::string tag = "<path class=\"map-cells\" d=\"";
  for (std::size_t at = html.find(tag); at != std::string::npos; at = html.find(tag, at + 1)) {
    const std::size_t start = at + tag.size(), end = html.find('"', start);
    for (std::size_t i = start; i < end; ++i) n += html[i] == 'M' ? 1 : 0;
  }
  return n;
}

}  // namespace

TEST_CASE("run: a planned run writes map.json and draws its cells, path and sub-goals",
          "[cli][run][report]") {
  const fs::path dir = fresh_directory("run_report", "planned");
  const auto r = run_fuzzynav({"run", kUTrap, "--navigator", kPlanned, "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find((dir / "map.json").string()) != std::string::npos);
  CHECK(r.out.find((dir / "report.html").string()) != std::string::npos);

  const auto map = nlohmann::json::parse(read(dir / "map.json"));
  const int width = map["width"].get<int>(), height = map["height"].get<int>();
  const auto& occupied = map["occupied"];
  // The U-trap's walls are seen: hundreds of cells (planned.json's are 0.2 m; the walls are 20 m
  // long or more).
  CHECK(occupied.size() > 100);
  CHECK(map["known_cells"].get<long>() > static_cast<long>(occupied.size()));
  long previous = -1;
  for (const auto& cell : occupied) {
    const int column = cell[0].get<int>(), row = cell[1].get<int>();
    CHECK((column >= 0 && column < width && row >= 0 && row < height));
    const long index = static_cast<long>(row) * width + column;
    CHECK(index > previous);  // row-major ascending, no repeats
    previous = index;
  }
  // The metrics count the same map.
  const auto metrics = nlohmann::json::parse(read(dir / "metrics.json"));
  CHECK(map["known_cells"] == metrics["map_cells_known"]);
  CHECK(map["time_s"].get<double>() <= metrics["sim_time_s"].get<double>());

  const std::string html = read(dir / "report.html");
  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(count(html, "<path class=\"map-cells\"") == 1);
  CHECK(drawn_cells(html) == occupied.size());  // every occupied cell, once
  CHECK(html.find(">map: occupied cells<") != std::string::npos);
  CHECK(html.find(">sub-goals<") != std::string::npos);
  CHECK(html.find("stroke-dasharray=\"1.5 3\"") != std::string::npos);  // the trail's dots
  // The run reached the goal with a path left to it or ended on it: the legend names the path
  // exactly when map.json has one.
  CHECK((html.find(">last planned path<") != std::string::npos) == (map["path"].size() >= 2));
}

TEST_CASE("run: the paper navigator writes no map.json and draws no layer", "[cli][run][report]") {
  const fs::path dir = fresh_directory("run_report", "paper");
  // A map.json an earlier planned run left in DIR: removed, it is not this run's.
  std::ofstream(dir / "map.json") << "{}";
  REQUIRE(fs::exists(dir / "map.json"));
  const auto r = run_fuzzynav({"run", kUTrap, "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_FALSE(fs::exists(dir / "map.json"));
  CHECK(r.out.find("map.json") == std::string::npos);
  const std::string html = read(dir / "report.html");
  CHECK(html.find("<svg") != std::string::npos);  // the path map and the speed charts
  CHECK(html.find("map-cells") == std::string::npos);
  CHECK(html.find("sub-goals") == std::string::npos);
  CHECK(html.find("last planned path") == std::string::npos);
  CHECK(html.find("purple squares") == std::string::npos);
}

TEST_CASE("compare: each controller's map draws its own navigator layers", "[cli][compare][report]") {
  const fs::path planned = fresh_directory("run_report", "compare_planned");
  const auto r = run_fuzzynav({"compare", kUTrap, "--navigator", kPlanned, "--out", planned.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string html = read(planned / "report.html");
  CHECK(count(html, "<path class=\"map-cells\"") == 2);
  std::size_t cells = 0;
  for (const char* run : {"kinematic", "dynamic"}) {
    REQUIRE(fs::exists(planned / run / "map.json"));
    cells += nlohmann::json::parse(read(planned / run / "map.json"))["occupied"].size();
  }
  CHECK(drawn_cells(html) == cells);
  CHECK(count(html, "purple squares") == 2);  // both captions say what the layers are

  const fs::path paper = fresh_directory("run_report", "compare_paper");
  const auto p = run_fuzzynav({"compare", kUTrap, "--out", paper.string()});
  INFO(p.err);
  REQUIRE(p.exit_code == 0);
  const std::string plain = read(paper / "report.html");
  CHECK(plain.find("map-cells") == std::string::npos);
  CHECK(plain.find("purple squares") == std::string::npos);
  CHECK_FALSE(fs::exists(paper / "kinematic" / "map.json"));
}

TEST_CASE("bench: the worst worlds' maps draw every run's layers", "[cli][bench][report]") {
  const fs::path dir = fresh_directory("run_report", "bench");
  const auto r =
      run_fuzzynav({"bench", "tests/cli/data/bench_tiny.json", "--navigator", kPlanned, "--controllers",
                    "dynamic", "--mu", "0.75", "--worst", "2", "--quiet", "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string html = read(dir / "report.html");
  // Two worst worlds, one run each: one cell layer per map, and the caption says what they are.
  CHECK(count(html, "<path class=\"map-cells\"") == 2);
  CHECK(drawn_cells(html) > 50);
  CHECK(count(html, "purple squares") == 2);

  const fs::path paper = fresh_directory("run_report", "bench_paper");
  const auto p = run_fuzzynav({"bench", "tests/cli/data/bench_tiny.json", "--controllers", "dynamic", "--mu",
                               "0.75", "--worst", "2", "--quiet", "--out", paper.string()});
  INFO(p.err);
  REQUIRE(p.exit_code == 0);
  CHECK(read(paper / "report.html").find("map-cells") == std::string::npos);
}
