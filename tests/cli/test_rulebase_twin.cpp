// SPDX-License-Identifier: GPL-3.0-or-later
// rulebases/rodic_mester.json must stay the JSON twin of rulebases/rodic_mester.fll: the same
// model apart from its `properties` (the mirror map), and the same outputs everywhere. When the
// FLL changes (e.g. closed-loop tuning of an MF), regenerate the twin as docs/rulebase.md says:
//
//   { echo '#@properties: {"mirror": {"course": "-course", "proximityRgt": "proximityLft", "yawrate":
//   "-yawrate"}}';
//     cat rulebases/rodic_mester.fll; } > /tmp/rodic_mester.fll
//   build/bin/fuzzynav convert /tmp/rodic_mester.fll rulebases/rodic_mester.json
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;
namespace fs = std::filesystem;

namespace {

const char* kRegenerate =
    "rulebases/rodic_mester.json is out of date: regenerate it from rulebases/rodic_mester.fll with the "
    "command in docs/rulebase.md (\"The JSON twin\")";

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The text without the line that starts with `prefix` (and that line, through `removed`).
std::string without_line(const std::string& text, const std::string& prefix, std::string& removed) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) {
      removed = line;
      continue;
    }
    out += line + "\n";
  }
  return out;
}

struct TempDir {
  fs::path path;
  TempDir() : path(fs::temp_directory_path() / ("fuzzynav_test_twin_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

}  // namespace

TEST_CASE("the JSON twin is the FLL rulebase's model, plus the mirror map", "[cli][rulebase]") {
  const TempDir dir;
  // Both through the same FLL writer: the canonical text of each model.
  const std::string from_fll = (dir.path / "from_fll.fll").string();
  const std::string from_json = (dir.path / "from_json.fll").string();
  REQUIRE(run_fuzzynav({"convert", "rulebases/rodic_mester.fll", from_fll}).exit_code == 0);
  REQUIRE(run_fuzzynav({"convert", "rulebases/rodic_mester.json", from_json}).exit_code == 0);
  std::string properties;
  const std::string twin = without_line(read(from_json), "#@properties:", properties);
  INFO(kRegenerate);
  CHECK(twin == read(from_fll));
  CHECK(
      properties ==
      R"(#@properties: {"mirror":{"course":"-course","proximityRgt":"proximityLft","yawrate":"-yawrate"}})");
}

TEST_CASE("the JSON twin gives the same outputs as the FLL rulebase", "[cli][rulebase]") {
  const TempDir dir;
  // 3000 random points over the input box, beyond it (lock-range clamps) and its corners.
  const std::string inputs = (dir.path / "inputs.csv").string();
  {
    std::ofstream csv(inputs);
    csv << "course,proximityFwd,proximityBck,proximityRgt,proximityLft,motion\n";
    std::mt19937_64 rng(2013);
    std::uniform_real_distribution<double> course(-1.8, 1.8), proximity(-0.1, 3.2), motion(-1.7, 1.7);
    csv.precision(17);
    for (int k = 0; k < 3000; ++k)
      csv << course(rng) << "," << proximity(rng) << "," << proximity(rng) << "," << proximity(rng) << ","
          << proximity(rng) << "," << motion(rng) << "\n";
    for (int corner = 0; corner < 64; ++corner)
      csv << ((corner & 1) ? 1.57 : -1.57) << "," << ((corner & 2) ? 3 : 0) << "," << ((corner & 4) ? 3 : 0)
          << "," << ((corner & 8) ? 3 : 0) << "," << ((corner & 16) ? 3 : 0) << ","
          << ((corner & 32) ? 1.5 : -1.5) << "\n";
  }
  const auto fll = run_fuzzynav({"eval", "rulebases/rodic_mester.fll", "--csv", inputs});
  const auto json = run_fuzzynav({"eval", "rulebases/rodic_mester.json", "--csv", inputs});
  REQUIRE(fll.exit_code == 0);
  REQUIRE(json.exit_code == 0);
  CHECK(std::count(fll.out.begin(), fll.out.end(), '\n') == 1 + 3000 + 64);
  INFO(kRegenerate);
  // The same model evaluates to the same bits: full-precision CSV, compared exactly.
  CHECK(json.out == fll.out);
}
