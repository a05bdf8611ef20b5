// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav convert, run as a user runs it.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;
namespace fs = std::filesystem;

namespace {
// A fresh directory for one test's outputs.
fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("fuzzynav_convert_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}
std::size_t file_count(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}
}  // namespace

TEST_CASE("convert: FLL -> JSON -> FLL gives back the same FLL text as FLL -> FLL", "[cli][convert]") {
  const fs::path dir = scratch("roundtrip");
  const std::string input = "rulebases/rodic_mester.fll";
  const auto to_json = run_fuzzynav({"convert", input, (dir / "rb.json").string()});
  CHECK(to_json.exit_code == 0);
  CHECK(to_json.out == input + " (FLL) -> " + (dir / "rb.json").string() + " (JSON)\n");
  CHECK(run_fuzzynav({"convert", (dir / "rb.json").string(), (dir / "back.fll").string()}).exit_code == 0);
  CHECK(run_fuzzynav({"convert", input, (dir / "direct.fll").string()}).exit_code == 0);
  CHECK(read(dir / "back.fll") == read(dir / "direct.fll"));
  CHECK(read(dir / "back.fll").find("rule: if course is STRAIGHT and proximityFwd is FAR") !=
        std::string::npos);
  // The written files validate.
  CHECK(run_fuzzynav({"validate", (dir / "rb.json").string(), (dir / "back.fll").string()}).exit_code == 0);
  fs::remove_all(dir);
}

TEST_CASE("convert: an invalid input writes nothing and exits 1", "[cli][convert]") {
  const fs::path dir = scratch("invalid");
  const auto r =
      run_fuzzynav({"convert", "tests/dsl/data/errors/missing_then.fll", (dir / "out.json").string()});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("missing_then.fll:17:29: error: expected 'then', found 'speed'") != std::string::npos);
  CHECK(r.err.find("nothing written") != std::string::npos);
  CHECK(file_count(dir) == 0);
  fs::remove_all(dir);
}

TEST_CASE("convert: a lossy conversion is refused, naming what would be lost, and leaves OUT as it was",
          "[cli][convert]") {
  const fs::path dir = scratch("lossy");
  const fs::path json = dir / "disabled.json";
  std::ofstream(json)
      << R"({"inputs": [{"name": "x", "range": [0, 1], "terms": [{"name": "A", "type": "Triangle", "parameters": [0, 0.5, 1]}]}],
 "outputs": [{"name": "y", "range": [0, 1], "aggregation": "Maximum", "defuzzifier": {"type": "Centroid"},
              "terms": [{"name": "Z", "type": "Triangle", "parameters": [0, 0.5, 1]}]}],
 "rule_blocks": [{"implication": "Minimum", "rules": [{"rule": "if x is A then y is Z", "enabled": false}]}]})";
  const fs::path out = dir / "out.fll";
  std::ofstream(out) << "previous content\n";
  const auto r = run_fuzzynav({"convert", json.string(), out.string()});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find(out.string() +
                   ": error: cannot write FLL without loss: rule 'if x is A then y is Z' is disabled, "
                   "which FLL cannot express") != std::string::npos);
  CHECK(r.err.find("refusing to convert") != std::string::npos);
  CHECK(read(out) == "previous content\n");
  CHECK(file_count(dir) == 2);  // no temporary left behind
  fs::remove_all(dir);
}

TEST_CASE("convert: an unknown extension is a usage error", "[cli][convert]") {
  const auto r = run_fuzzynav({"convert", "rulebases/rodic_mester.fll", "out.txt"});
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("cannot tell the format of 'out.txt'") != std::string::npos);
  CHECK(run_fuzzynav({"convert", "rulebases/rodic_mester.fll"}).exit_code == 2);
}

TEST_CASE("convert: an unwritable output is an error, not a crash", "[cli][convert]") {
  const auto r = run_fuzzynav({"convert", "rulebases/rodic_mester.fll", "/nonexistent/dir/out.json"});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("cannot write '/nonexistent/dir/out.json'") != std::string::npos);
}

TEST_CASE("convert: .fis -> FLL -> .fis keeps the model, FLL -> .fis warns about MATLAB semantics",
          "[cli][convert]") {
  const fs::path dir = scratch("fis");
  const std::string input = "tests/dsl/data/fis/mamdani_mfs.fis";
  CHECK(run_fuzzynav({"convert", input, (dir / "m.fll").string()}).exit_code == 0);
  CHECK(read(dir / "m.fll").rfind("#@semantics: matlab\n", 0) == 0);
  CHECK(run_fuzzynav({"convert", (dir / "m.fll").string(), (dir / "m.fis").string()}).exit_code == 0);
  CHECK(run_fuzzynav({"convert", input, (dir / "direct.fis").string()}).exit_code == 0);
  CHECK(read(dir / "m.fis") == read(dir / "direct.fis"));
  const auto navigator = run_fuzzynav({"convert", "rulebases/rodic_mester.fll", (dir / "nav.fis").string()});
  CHECK(navigator.exit_code == 0);
  CHECK(navigator.err.find("warning: in .fis: the model has fuzzylite semantics") != std::string::npos);
  CHECK(read(dir / "nav.fis").find("DefuzzMethod='centroid'") != std::string::npos);
  // A term type .fis lacks is refused.
  const auto refused =
      run_fuzzynav({"convert", "tests/dsl/data/valid/fuzzylite_style.fll", (dir / "ramp.fis").string()});
  CHECK(refused.exit_code == 1);
  CHECK(refused.err.find("is a Ramp, which has no .fis membership function") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "ramp.fis"));
  fs::remove_all(dir);
}
