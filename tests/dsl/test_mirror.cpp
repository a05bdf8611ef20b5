// SPDX-License-Identifier: GPL-3.0-or-later
// The mirror map a rulebase declares in its properties (dsl/mirror.hpp), as coverage's symmetry
// check and the tuner's mirror ties read it.
#include <catch2/catch.hpp>

#include <string>

#include "dsl/mirror.hpp"
#include "dsl/rulebase.hpp"

namespace {
using namespace fuzzynav;

fuzzy::EngineModel paper_with_properties(const std::string& properties) {
  dsl::LoadResult loaded =
      dsl::load_rulebase(std::string(FUZZYNAV_SOURCE_DIR) + "/rulebases/rodic_mester.fll");
  REQUIRE(loaded.model);
  loaded.model->properties_json = properties;
  return *loaded.model;
}
}  // namespace

TEST_CASE("mirror: the declared map is read and described as people write it", "[mirror]") {
  const fuzzy::EngineModel model = paper_with_properties(
      R"({"mirror": {"course": "-course", "proximityRgt": "proximityLft", "yawrate": "-yawrate"}})");
  std::string error = "stale";
  const auto mirror = dsl::declared_mirror(model, error);
  REQUIRE(mirror);
  CHECK(error.empty());
  // The swap is implied both ways and written once.
  CHECK(dsl::describe_mirror(model, *mirror) ==
        "course -> -course, proximityRgt <-> proximityLft, yawrate -> -yawrate");
}

TEST_CASE("mirror: no map is not an error, and properties other tools use are left alone", "[mirror]") {
  for (const std::string properties : {"", "[1, 2]", "\"a note\"", "{}", R"({"author": "x"})"}) {
    INFO(properties);
    std::string error = "stale";
    CHECK_FALSE(dsl::declared_mirror(paper_with_properties(properties), error));
    CHECK(error.empty());
  }
}

TEST_CASE("mirror: a malformed map names what is wrong", "[mirror]") {
  const auto error_of = [](const std::string& properties) {
    std::string error;
    CHECK_FALSE(dsl::declared_mirror(paper_with_properties(properties), error));
    return error;
  };
  CHECK(error_of("{not json") == "properties: not valid JSON");
  CHECK(error_of(R"({"mirror": ["course"]})").find("properties.mirror: expected an object") == 0);
  CHECK(error_of(R"({"mirror": {"course": 1}})") ==
        "properties.mirror.course: expected a string \"[-]variable\"");
  // An unknown variable is refused by the model check, with the properties prefix.
  const std::string unknown = error_of(R"({"mirror": {"heading": "-heading"}})");
  CHECK(unknown.rfind("properties.", 0) == 0);
  CHECK(unknown.find("heading") != std::string::npos);
}
