// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav generate, run as a user runs it.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fuzzynav_test_generate_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("generate: a seed writes the same file twice, the file runs as a scenario", "[cli][generate]") {
  const fs::path dir = scratch("same");
  for (const std::string kind : {"maze", "barn", "room"}) {
    INFO(kind);
    const std::string a = (dir / (kind + "_a.json")).string(), b = (dir / (kind + "_b.json")).string();
    const auto first =
        run_fuzzynav({"generate", kind, "--seed", "5", "-o", a, "--rulebase", "rulebases/rodic_mester.fll"});
    REQUIRE(first.exit_code == 0);
    CHECK(first.out.find("optimal path") != std::string::npos);
    const auto second =
        run_fuzzynav({"generate", kind, "--seed", "5", "-o", b, "--rulebase", "rulebases/rodic_mester.fll"});
    REQUIRE(second.exit_code == 0);
    CHECK(slurp(a) == slurp(b));
    const auto json = nlohmann::json::parse(slurp(a));
    CHECK(json["metadata"]["generator"] == kind);
    CHECK(json["metadata"]["seed"] == 5);
    CHECK(json["metadata"]["optimal_path_length_m"].get<double>() > 1.0);
    // The rulebase is written relative to the file, so the scenario runs from anywhere.
    const auto dump = run_fuzzynav({"run", a, "--dump-scenario"}, {}, dir.string());
    CHECK(dump.exit_code == 0);
    CHECK(dump.out.find("\"rulebase\": \"") != std::string::npos);
  }
  const auto other = run_fuzzynav({"generate", "maze", "--seed", "6", "-o", (dir / "other.json").string()});
  REQUIRE(other.exit_code == 0);
  CHECK(slurp(dir / "other.json") != slurp(dir / "maze_a.json"));
}

TEST_CASE("generate: settings are flags, --svg draws the world with its optimal path", "[cli][generate]") {
  const fs::path dir = scratch("settings");
  const auto r =
      run_fuzzynav({"generate", "maze", "--seed", "1", "--rows", "2", "--cols", "7", "--corridor-width",
                    "1.8", "-o", (dir / "m.json").string(), "--svg", (dir / "m.svg").string()});
  REQUIRE(r.exit_code == 0);
  const auto json = nlohmann::json::parse(slurp(dir / "m.json"));
  CHECK(json["metadata"]["settings"]["rows"] == 2);
  CHECK(json["metadata"]["settings"]["cols"] == 7);
  CHECK(json["metadata"]["settings"]["corridor_width"] == 1.8);
  CHECK(json["walls"][0]["points"][1][0] == 12.6);  // 7 cells of 1.8 m
  const std::string svg = slurp(dir / "m.svg");
  CHECK(svg.rfind("<svg", 0) == 0);
  CHECK(svg.find("optimal path") != std::string::npos);
  // "-" writes to stdout.
  const auto out = run_fuzzynav({"generate", "room", "--seed", "1", "-o", "-"});
  CHECK(out.exit_code == 0);
  CHECK(nlohmann::json::parse(out.out)["metadata"]["generator"] == "room");
}

TEST_CASE("generate: bad kinds and settings are usage errors, an impossible world fails, leaving no file",
          "[cli][generate]") {
  const fs::path dir = scratch("bad");
  const std::string out = (dir / "x.json").string();
  const auto kind = run_fuzzynav({"generate", "labyrinth", "--seed", "1", "-o", out});
  CHECK(kind.exit_code == 2);
  CHECK(kind.err.find("KIND must be one of maze, barn, room") != std::string::npos);
  const auto range = run_fuzzynav({"generate", "barn", "--seed", "1", "--fill", "2", "-o", out});
  CHECK(range.exit_code == 2);
  CHECK(range.err.find("--fill: setting \"fill\" must be in [0, 0.95], got 2") != std::string::npos);
  const auto foreign = run_fuzzynav({"generate", "barn", "--seed", "1", "--corridor-width", "2", "-o", out});
  CHECK(foreign.exit_code == 2);
  CHECK(foreign.err.find("no setting \"corridor_width\"") != std::string::npos);
  const auto fraction = run_fuzzynav({"generate", "maze", "--seed", "1", "--rows", "2.5", "-o", out});
  CHECK(fraction.exit_code == 2);
  const auto seedless = run_fuzzynav({"generate", "maze", "-o", out});
  CHECK(seedless.exit_code == 2);
  // A negative seed is refused, not wrapped to 2^64 - 1.
  const auto negative = run_fuzzynav({"generate", "maze", "--seed", "-1", "--output", out});
  CHECK(negative.exit_code == 2);
  CHECK(negative.err.find("--seed: must be a whole number >= 0, got -1") != std::string::npos);
  const auto impossible = run_fuzzynav({"generate", "barn", "--seed", "1", "--fill", "0.95", "--smooth", "0",
                                        "--rows", "5", "--cols", "5", "-o", out});
  CHECK(impossible.exit_code == 1);
  CHECK(impossible.err.find("passed the checks in 1000 attempts") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
  CHECK(fs::is_empty(dir));
}

TEST_CASE("generate: -o, --out and --output name the same file", "[cli][generate]") {
  const fs::path dir = scratch("aliases");
  fs::create_directories(dir);
  std::vector<std::string> texts;
  for (const std::string flag : {"-o", "--out", "--output"}) {
    const fs::path file = dir / (flag.substr(flag.find_first_not_of('-')) + ".json");
    const auto r = run_fuzzynav({"generate", "room", "--seed", "3", flag, file.string()});
    INFO(flag << ": " << r.err);
    CHECK(r.exit_code == 0);
    std::ifstream in(file, std::ios::binary);
    texts.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  CHECK(!texts[0].empty());
  CHECK(texts[0] == texts[1]);
  CHECK(texts[1] == texts[2]);
}
