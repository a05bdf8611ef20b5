// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav plot scenario: a hand-made scenario drawn before it is run (issue 18): its walls,
// obstacles, start, target, sectors and optimal path; a scenario without a route is drawn with a
// warning; a bad file is refused with its position.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("plot scenario: the paper's labyrinth with its sectors and optimal path", "[cli][plot]") {
  const fs::path dir = fuzzynav::test::fresh_directory("plot_scenario", "labyrinth");
  const fs::path svg = dir / "labyrinth.svg";
  const auto r = run_fuzzynav({"plot", "scenario", "scenarios/paper_labyrinth.json", "-o", svg.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  const std::string text = slurp(svg);
  CHECK(text.rfind("<svg", 0) != std::string::npos);
  // The stored optimal path length (metadata) in the title, the path and the three sectors drawn.
  CHECK(text.find("paper_labyrinth: optimal path 35.66 m") != std::string::npos);
  CHECK(text.find(">optimal path<") != std::string::npos);
  for (const char* sector : {">sector A<", ">sector B<", ">sector C<"})
    CHECK(text.find(sector) != std::string::npos);
  CHECK(text.find(">start<") != std::string::npos);
  // Seven obstacles: each a shape of its own.
  CHECK(count(text, "<polyline") >= 4);  // 3 sectors + the path at least

  // "-" is stdout.
  const auto out = run_fuzzynav({"plot", "scenario", "scenarios/paper_s_bend_low_mu.json", "-o", "-"});
  REQUIRE(out.exit_code == 0);
  CHECK(out.out.rfind("<svg", 0) == 0);
  CHECK(out.out.find("paper_s_bend_low_mu: optimal path") != std::string::npos);
}

TEST_CASE("plot scenario: no route is a warning, a bad file an error with its position", "[cli][plot]") {
  const fs::path dir = fuzzynav::test::fresh_directory("plot_scenario", "errors");
  // The target behind the closed box: no route.
  const auto r =
      run_fuzzynav({"plot", "scenario", "tests/sim/data/wall_ahead.json", "-o", (dir / "a.svg").string()});
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("warning: the robot has no path from the start to the target") != std::string::npos);
  CHECK(slurp(dir / "a.svg").find("no path from the start to the target") != std::string::npos);

  {
    std::ofstream(dir / "bad.json")
        << "{\n  \"start\": {\"x\": 0, \"y\": 0},\n  \"target\": [1, 2],\n  \"gaol_radius\": 1\n}\n";
  }
  const auto bad =
      run_fuzzynav({"plot", "scenario", (dir / "bad.json").string(), "-o", (dir / "b.svg").string()});
  CHECK(bad.exit_code == 1);
  CHECK(bad.err.find("bad.json:4:3: error: unknown member \"gaol_radius\"") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "b.svg"));
  const auto usage = run_fuzzynav({"plot", "scenario", "scenarios/paper_labyrinth.json"});
  CHECK(usage.exit_code == 2);
}
