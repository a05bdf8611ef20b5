// SPDX-License-Identifier: GPL-3.0-or-later
// Writers: FLL -> model -> FLL / JSON -> model is lossless for every rulebase in rulebases/ and
// every valid test file, and conversions the target cannot express are refused.
#include <catch2/catch.hpp>

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "dsl/rulebase.hpp"
#include "model_compare.hpp"

namespace {
using namespace fuzzynav;
namespace fs = std::filesystem;

std::vector<fs::path> valid_fll_files() {
  std::vector<fs::path> files;
  for (const char* directory : {"/rulebases", "/tests/dsl/data/valid"})
    for (const auto& entry : fs::directory_iterator(std::string(FUZZYNAV_SOURCE_DIR) + directory))
      if (entry.path().extension() == ".fll") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

fuzzy::EngineModel parse(const std::string& text, dsl::Format format, const std::string& name) {
  const dsl::LoadResult result = dsl::parse_rulebase(text, format, name);
  INFO(name << ":\n" << dsl::format(result.diagnostics) << "\n--- text:\n" << text);
  REQUIRE(result.model.has_value());
  return *result.model;
}

std::string write(const fuzzy::EngineModel& model, dsl::Format format) {
  const dsl::WriteResult result = dsl::write_rulebase(model, format);
  INFO(dsl::format(result.diagnostics));
  REQUIRE(result.text.has_value());
  return *result.text;
}

fuzzy::EngineModel small_model() {
  return parse(
      "InputVariable: x\n  range: 0 1\n  term: A Triangle 0 0.5 1\nOutputVariable: y\n  range: 0 1\n"
      "  aggregation: Maximum\n  defuzzifier: Centroid 100\n  term: Z Triangle 0 0.5 1\n"
      "RuleBlock: rb\n  implication: Minimum\n  rule: if x is A then y is Z\n",
      dsl::Format::Fll, "small.fll");
}
}  // namespace

TEST_CASE("round trip: FLL -> FLL and FLL -> JSON -> FLL give the same model, for every valid file",
          "[round-trip]") {
  const auto files = valid_fll_files();
  REQUIRE(files.size() >= 6);
  for (const fs::path& path : files) {
    SECTION(path.filename().string()) {
      const fuzzy::EngineModel original =
          parse(test::read_file(path.string()), dsl::Format::Fll, path.string());
      const std::string fll = write(original, dsl::Format::Fll);
      const fuzzy::EngineModel from_fll = parse(fll, dsl::Format::Fll, "written.fll");
      CHECK(test::model_difference(original, from_fll) == "");
      const std::string json = write(original, dsl::Format::Json);
      const fuzzy::EngineModel from_json = parse(json, dsl::Format::Json, "written.json");
      CHECK(test::model_difference(original, from_json) == "");
      const fuzzy::EngineModel back = parse(write(from_json, dsl::Format::Fll), dsl::Format::Fll, "back.fll");
      CHECK(test::model_difference(original, back) == "");
      // Writing is deterministic: the same model gives the same text.
      CHECK(write(from_fll, dsl::Format::Fll) == fll);
      CHECK(write(from_json, dsl::Format::Json) == json);
    }
  }
}

TEST_CASE("round trip: numbers keep every digit (fuzzylite's exporter rounds to 3 decimals)",
          "[round-trip]") {
  fuzzy::EngineModel model = small_model();
  const double awkward[] = {0.1 + 0.2, 1.0 / 3.0, 1e-300, 123456789.123456789, -2.5e-7, 5e-324};
  auto& triangle = std::get<fuzzy::Triangle>(model.inputs[0].terms[0].shape);
  for (double value : awkward) {
    triangle.vertex_b = value;
    model.inputs[0].minimum = -1e9;
    model.inputs[0].maximum = 1e9;
    for (dsl::Format format : {dsl::Format::Fll, dsl::Format::Json}) {
      const fuzzy::EngineModel back = parse(write(model, format), format, "numbers");
      CHECK(std::get<fuzzy::Triangle>(back.inputs[0].terms[0].shape).vertex_b == value);
    }
  }
  // fuzzylite's style where it is exact: 0.25 is written "0.250".
  triangle.vertex_b = 0.25;
  CHECK(write(model, dsl::Format::Fll).find("term: A Triangle 0.000 0.250 1.000") != std::string::npos);
}

TEST_CASE("round trip: properties and semantics survive FLL (as #@ directives) and JSON", "[round-trip]") {
  fuzzy::EngineModel model = small_model();
  model.properties_json = R"({"mirror":{"x":"x"},"list":[1,2.5,"three"],"nested":{"b":1,"a":2}})";
  model.semantics = fuzzy::Semantics::Matlab;
  for (dsl::Format format : {dsl::Format::Fll, dsl::Format::Json}) {
    const fuzzy::EngineModel back = parse(write(model, format), format, "properties");
    CHECK(back.properties_json == model.properties_json);  // key order kept
    CHECK(back.semantics == fuzzy::Semantics::Matlab);
  }
}

TEST_CASE("round trip: rule texts are kept as written when they still read as the same rule",
          "[round-trip]") {
  fuzzy::EngineModel model = small_model();
  model.rule_blocks[0].rules[0].text = "if  (x is A)  then y is Z";  // odd spacing, redundant parentheses
  CHECK(write(model, dsl::Format::Fll).find("rule: if  (x is A)  then y is Z\n") != std::string::npos);
  // A text that no longer matches the structure (e.g. after an edit of the model) is rebuilt.
  model.rule_blocks[0].rules[0].weight = 0.5;
  CHECK(write(model, dsl::Format::Fll).find("rule: if x is A then y is Z with 0.500\n") != std::string::npos);
  model.rule_blocks[0].rules[0].text.clear();
  CHECK(write(model, dsl::Format::Json).find("\"if x is A then y is Z with 0.500\"") != std::string::npos);
}

TEST_CASE("writers: what FLL cannot express is refused, not lost", "[round-trip]") {
  fuzzy::EngineModel disabled = small_model();
  disabled.rule_blocks[0].rules[0].enabled = false;
  const auto fll = dsl::write_rulebase(disabled, dsl::Format::Fll);
  CHECK_FALSE(fll.text.has_value());
  REQUIRE(fll.diagnostics.size() == 1);
  CHECK(fll.diagnostics[0].message ==
        "cannot write FLL without loss: rule 'if x is A then y is Z' is disabled, which FLL cannot express");
  // JSON can: {"rule": ..., "enabled": false}.
  const fuzzy::EngineModel back =
      parse(write(disabled, dsl::Format::Json), dsl::Format::Json, "disabled.json");
  CHECK_FALSE(back.rule_blocks[0].rules[0].enabled);

  fuzzy::EngineModel comment = small_model();
  comment.inputs[0].description = "speed # in m/s";
  CHECK_FALSE(dsl::write_rulebase(comment, dsl::Format::Fll).text.has_value());
  CHECK(dsl::write_rulebase(comment, dsl::Format::Json).text.has_value());

  fuzzy::EngineModel infinite = small_model();
  infinite.inputs[0].maximum = std::numeric_limits<double>::infinity();
  CHECK_FALSE(dsl::write_rulebase(infinite, dsl::Format::Fll).text.has_value());
  CHECK_FALSE(dsl::write_rulebase(infinite, dsl::Format::Json).text.has_value());
}
