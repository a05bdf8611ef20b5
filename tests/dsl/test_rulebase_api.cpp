// SPDX-License-Identifier: GPL-3.0-or-later
// The public API around the readers: formats, files that cannot be read, limits.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "dsl/rulebase.hpp"

namespace {
using namespace fuzzynav;
namespace fs = std::filesystem;

fs::path temporary_file(const std::string& name, const std::string& content) {
  const fs::path path =
      fs::temp_directory_path() / ("fuzzynav_dsl_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

std::string only_error(const dsl::LoadResult& result) {
  REQUIRE_FALSE(result.model.has_value());
  REQUIRE(result.diagnostics.size() == 1);
  CHECK(result.diagnostics[0].severity == dsl::Severity::Error);
  return result.diagnostics[0].message;
}
}  // namespace

TEST_CASE("api: the format comes from the file extension, in any case", "[api]") {
  CHECK(dsl::format_from_extension("a/b.fll") == dsl::Format::Fll);
  CHECK(dsl::format_from_extension("b.JSON") == dsl::Format::Json);
  CHECK(dsl::format_from_extension("b.Fis") == dsl::Format::Fis);
  CHECK_FALSE(dsl::format_from_extension("b.txt").has_value());
  CHECK_FALSE(dsl::format_from_extension("fll").has_value());
  CHECK(dsl::extension_of(dsl::Format::Json) == ".json");
  CHECK(dsl::name_of(dsl::Format::Fis) == "FIS");
}

TEST_CASE("api: a missing file, a directory and an unknown extension are diagnostics", "[api]") {
  CHECK(only_error(dsl::load_rulebase("/nonexistent/dir/x.fll")) == "cannot open the rulebase");
  CHECK(only_error(dsl::load_rulebase(fs::temp_directory_path() / ".", dsl::Format::Fll)).find("directory") !=
        std::string::npos);
  const auto unknown = dsl::load_rulebase("notes.txt");
  CHECK(only_error(unknown).find("unknown rulebase format '.txt'") != std::string::npos);
  CHECK(unknown.diagnostics[0].file == "notes.txt");
}

TEST_CASE("api: load_rulebase reads a file and names it in diagnostics", "[api]") {
  const fs::path path = temporary_file("ok.fll",
                                       "InputVariable: x\n  range: 0 1\n  term: A Triangle 0 0.5 1\n"
                                       "OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n"
                                       "  defuzzifier: Centroid 100\n  term: Z Triangle 0 0.5 1\n"
                                       "RuleBlock: rb\n  implication: Minimum\n"
                                       "  rule: if x is A then y is Z with 2\n");
  const dsl::LoadResult result = dsl::load_rulebase(path);
  fs::remove(path);
  REQUIRE(result.model.has_value());
  REQUIRE(result.diagnostics.size() == 1);
  CHECK(result.diagnostics[0].file == path.string());
  CHECK(result.diagnostics[0].line == 11);
}

TEST_CASE("api: a file larger than the limit is refused without reading it all", "[api]") {
  const fs::path path = temporary_file("big.fll", std::string(dsl::kMaxFileBytes + 10, '#'));
  const std::string message = only_error(dsl::load_rulebase(path));
  fs::remove(path);
  CHECK(message.find("more than the limit") != std::string::npos);
}

TEST_CASE("api: a file of one enormous line is one diagnostic, for FLL and .fis", "[api]") {
  const std::string line(dsl::kMaxLineBytes * 3, 'a');
  for (dsl::Format format : {dsl::Format::Fll, dsl::Format::Fis}) {
    const auto result = dsl::parse_rulebase(line, format, "huge");
    CHECK(only_error(result) ==
          "line is 196608 bytes long, more than the limit of 65536: this is not a rulebase");
    CHECK(result.diagnostics[0].line == 1);
    // The quoted source line is cut for display (dsl::format keeps ~100 bytes of it).
    CHECK(dsl::format(result.diagnostics).size() < 400);
  }
}

TEST_CASE("api: empty, binary and non-UTF-8 text", "[api]") {
  CHECK(only_error(dsl::parse_rulebase("", dsl::Format::Json, "e.json")) ==
        "empty file: expected a rulebase");
  CHECK(only_error(dsl::parse_rulebase(std::string("ab\0cd", 5), dsl::Format::Fll, "b.fll")) ==
        "binary file (NUL byte at offset 2): a rulebase is UTF-8 text");
  // An overlong encoding of '/' and a lone surrogate are not UTF-8 either.
  CHECK(only_error(dsl::parse_rulebase("x \xC0\xAF", dsl::Format::Fll, "u.fll"))
            .find("invalid UTF-8 (byte 0xC0)") == 0);
  CHECK(only_error(dsl::parse_rulebase("x \xED\xA0\x80", dsl::Format::Fll, "u.fll"))
            .find("invalid UTF-8 (byte 0xED)") == 0);
}

TEST_CASE("api: valid multi-byte UTF-8 is accepted in descriptions", "[api]") {
  const auto result = dsl::parse_rulebase(
      "Engine: e\ndescription: Geschwindigkeit in m/s, 速度 \xF0\x9F\x9A\x97\nInputVariable: x\n  range: 0 "
      "1\n"
      "  term: A Triangle 0 0.5 1\nOutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n"
      "  defuzzifier: Centroid 100\n  term: Z Triangle 0 0.5 1\nRuleBlock: rb\n  implication: Minimum\n"
      "  rule: if x is A then y is Z\n",
      dsl::Format::Fll, "utf8.fll");
  REQUIRE(result.model.has_value());
  CHECK(result.model->description.find("速度") != std::string::npos);
}
