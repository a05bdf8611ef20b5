// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "sim/scenario.hpp"

using namespace fuzzynav::sim;
namespace fs = std::filesystem;

namespace {
const char* kMinimal = R"({
  "start": {"x": 1, "y": 2, "heading": 0.5},
  "target": [10, 2]
})";

ScenarioLoad parse(const std::string& text) { return parse_scenario(text, "test.json", "/base"); }

// The single diagnostic of a failed parse.
fuzzynav::dsl::Diagnostic only_error(const std::string& text) {
  const ScenarioLoad load = parse(text);
  REQUIRE_FALSE(load.scenario);
  REQUIRE(load.diagnostics.size() == 1);
  return load.diagnostics.front();
}
}  // namespace

TEST_CASE("a minimal scenario takes every default", "[scenario]") {
  const ScenarioLoad load = parse(kMinimal);
  REQUIRE(load.diagnostics.empty());
  REQUIRE(load.scenario);
  const Scenario& s = *load.scenario;
  CHECK(s.start.x == 1.0);
  CHECK(s.start.y == 2.0);
  CHECK(s.start.heading == 0.5);
  CHECK(s.target == Vec2{10.0, 2.0});
  CHECK(s.controller == ControllerKind::Dynamic);
  CHECK(s.engine == EngineKind::Native);
  CHECK(s.goal_radius == 0.3);
  CHECK(s.ground.mu == 0.75);
  CHECK(s.sensors.range == 2.0);
  CHECK(s.sensors.nothing_seen == 3.0);
  CHECK(s.sensors.rays_per_sector == 7);
  CHECK(s.timing.physics_step == 0.001);
  CHECK(s.timing.navigation_period == 0.05);
  CHECK(s.timing.physics_steps_per_navigation() == 50);
  CHECK(s.stuck.enabled);
  CHECK(s.vehicle.empty());
  CHECK(s.rulebase.empty());
}

TEST_CASE("every kind of geometry is read", "[scenario]") {
  const ScenarioLoad load = parse(R"({
    "start": {"x": 0, "y": 0},
    "target": [5, 0],
    "controller": "kinematic",
    "engine": "fuzzylite",
    "walls": [[[0, -1], [10, -1]], {"points": [[0, 1], [10, 1], [10, 3]], "closed": true}],
    "obstacles": [
      {"type": "rectangle", "center": [3, 0], "size": [0.4, 0.2], "angle": 0.3},
      {"type": "circle", "center": [4, 0.5], "radius": 0.1},
      {"type": "polygon", "points": [[6, 0], [7, 0], [6.5, 0.5]]}
    ],
    "ground": {"mu": 0.6, "rolling_resistance": 0.03},
    "zones": [{"name": "wet", "polygon": [[2, -1], [4, -1], [4, 1], [2, 1]], "mu": 0.45}],
    "metadata": {"generator": "hand", "optimal_path_length": 5}
  })");
  REQUIRE(load.diagnostics.empty());
  const Scenario& s = *load.scenario;
  CHECK(s.controller == ControllerKind::Kinematic);
  CHECK(s.engine == EngineKind::Fuzzylite);
  REQUIRE(s.walls.size() == 2);
  CHECK(s.walls[0].points.size() == 2);
  CHECK_FALSE(s.walls[0].closed);
  CHECK(s.walls[1].closed);
  REQUIRE(s.obstacles.size() == 3);
  REQUIRE(std::holds_alternative<RectangleObstacle>(s.obstacles[0]));
  CHECK(std::get<RectangleObstacle>(s.obstacles[0]).angle == 0.3);
  CHECK(std::get<CircleObstacle>(s.obstacles[1]).radius == 0.1);
  CHECK(std::get<PolygonObstacle>(s.obstacles[2]).points.size() == 3);
  REQUIRE(s.zones.size() == 1);
  // A zone's unset properties are resolved from the scenario's ground.
  CHECK(s.zones[0].mu == 0.45);
  CHECK(s.zones[0].rolling_resistance == 0.03);
  CHECK(s.zones[0].slope == 0.0);
  CHECK(s.metadata.find("optimal_path_length") != std::string::npos);
}

TEST_CASE("a scenario survives writing and reading back", "[scenario]") {
  const ScenarioLoad first = parse(R"({
    "name": "round trip", "start": {"x": 0.1, "y": -0.2, "heading": 3.0}, "target": [5, 0.7],
    "walls": [[[0, -1], [10, -1]]],
    "obstacles": [{"type": "circle", "center": [4, 0.5], "radius": 0.1},
                  {"type": "rectangle", "center": [3, 0], "size": [0.4, 0.2]}],
    "zones": [{"polygon": [[2, -1], [4, -1], [4, 1]], "slope": 0.1, "slope_direction": 1.0}],
    "sensors": {"noise_sigma": 0.01, "seed": 18446744073709551615},
    "timing": {"physics_step": 0.002, "navigation_period": 0.1},
    "metadata": {"k": [1, 2]}
  })");
  REQUIRE(first.diagnostics.empty());
  const std::string text = to_json_text(*first.scenario);
  const ScenarioLoad second = parse(text);
  INFO(text);
  REQUIRE(second.diagnostics.empty());
  CHECK(to_json_text(*second.scenario) == text);
  CHECK(second.scenario->sensors.seed == 18446744073709551615ull);
  CHECK(second.scenario->zones[0].slope == 0.1);
  // Every default is written out.
  CHECK(text.find("\"stuck\"") != std::string::npos);
  CHECK(text.find("\"cone_width\"") != std::string::npos);
  CHECK(text.find("\"physics_step\": 0.002") != std::string::npos);
}

TEST_CASE("relative paths resolve against the scenario's folder and are written relative to a folder",
          "[scenario]") {
  const ScenarioLoad load = parse_scenario(
      R"({"start": {"x": 0, "y": 0}, "target": [1, 0], "vehicle": "vehicles/robulab10.json",
          "rulebase": "../rulebases/rodic_mester.fll"})",
      "s.json", "/data/scenarios");
  REQUIRE(load.diagnostics.empty());
  CHECK(load.scenario->vehicle == "/data/scenarios/vehicles/robulab10.json");
  CHECK(load.scenario->rulebase == "/data/rulebases/rodic_mester.fll");
  const std::string text = to_json_text(*load.scenario, "/data/out/run1");
  CHECK(text.find("\"../../scenarios/vehicles/robulab10.json\"") != std::string::npos);
  CHECK(text.find("\"../../rulebases/rodic_mester.fll\"") != std::string::npos);
}

TEST_CASE("scenario errors name the JSON path, line and column", "[scenario]") {
  SECTION("a misspelt member, with a suggestion") {
    const auto d = only_error(R"({
  "start": {"x": 1, "y": 2},
  "target": [10, 2],
  "goal_raduis": 0.5
})");
    CHECK(d.json_path == "/goal_raduis");
    CHECK(d.line == 4);
    CHECK(d.column == 3);
    CHECK(d.message.find("did you mean \"goal_radius\"") != std::string::npos);
    CHECK(fuzzynav::dsl::format(d).rfind("test.json:4:3: error: ", 0) == 0);
  }
  SECTION("a value of the wrong type") {
    const auto d = only_error(R"({"start": {"x": "one", "y": 2}, "target": [10, 2]})");
    CHECK(d.json_path == "/start/x");
    CHECK(d.line == 1);
    CHECK(d.column == 17);
    CHECK(d.message.find("expected a number, found a string") != std::string::npos);
  }
  SECTION("a value out of range") {
    const auto d = only_error(R"({"start": {"x": 1, "y": 2}, "target": [10, 2],
      "zones": [{"polygon": [[0,0],[1,0],[1,1]], "mu": -0.2}]})");
    CHECK(d.json_path == "/zones/0/mu");
    CHECK(d.line == 2);
    CHECK(d.message.find("out of range") != std::string::npos);
  }
  SECTION("a missing member points at its object") {
    const auto d = only_error("{\"start\": {\"x\": 1},\n \"target\": [10, 2]}");
    CHECK(d.json_path == "/start/y");
    CHECK(d.line == 1);
    CHECK(d.column == 11);
    CHECK(d.message.find("missing member \"y\"") != std::string::npos);
  }
  SECTION("a missing required top-level member") {
    const auto d = only_error(R"({"start": {"x": 1, "y": 2}})");
    CHECK(d.json_path == "/target");
    CHECK(d.line == 1);
    CHECK(d.column == 1);
  }
  SECTION("a bad point deep inside the walls") {
    const auto d = only_error(
        "{\"start\": {\"x\": 1, \"y\": 2}, \"target\": [10, 2],\n"
        " \"walls\": [[[0, 0], [1, 0]],\n"
        "           {\"points\": [[0, 1], [1, 1, 5]]}]}");
    CHECK(d.json_path == "/walls/1/points/1");
    CHECK(d.line == 3);
    CHECK(d.column == 32);
    CHECK(d.message.find("[x, y]") != std::string::npos);
  }
  SECTION("an unknown obstacle type") {
    const auto d = only_error(R"({"start": {"x": 1, "y": 2}, "target": [10, 2],
      "obstacles": [{"type": "cirle", "center": [1, 1], "radius": 1}]})");
    CHECK(d.json_path == "/obstacles/0/type");
    CHECK(d.message.find("did you mean \"circle\"") != std::string::npos);
  }
  SECTION("an unknown controller") {
    const auto d = only_error(R"({"start": {"x": 1, "y": 2}, "target": [10, 2], "controller": "dynamics"})");
    CHECK(d.json_path == "/controller");
    CHECK(d.message.find("did you mean \"dynamic\"") != std::string::npos);
  }
  SECTION("a navigation period that is not a whole number of physics steps") {
    const auto d = only_error(R"({"start": {"x": 1, "y": 2}, "target": [10, 2],
      "timing": {"physics_step": 0.001, "navigation_period": 0.0505}})");
    CHECK(d.json_path == "/timing/navigation_period");
    CHECK(d.line == 2);
    CHECK(d.message.find("whole multiple") != std::string::npos);
  }
  SECTION("a degenerate polygon") {
    const auto d = only_error(R"({"start": {"x": 1, "y": 2}, "target": [10, 2],
      "obstacles": [{"type": "polygon", "points": [[0, 0], [1, 1], [2, 2]]}]})");
    CHECK(d.json_path == "/obstacles/0/points");
    CHECK(d.message.find("zero area") != std::string::npos);
  }
  SECTION("a wall with one point") {
    const auto d = only_error(R"({"start": {"x": 1, "y": 2}, "target": [10, 2], "walls": [[[0, 0]]]})");
    CHECK(d.json_path == "/walls/0/points");
    CHECK(d.column == 58);  // located at the shorthand wall itself
  }
  SECTION("a rays_per_sector that is not a whole number") {
    const auto d =
        only_error(R"({"start": {"x": 1, "y": 2}, "target": [10, 2], "sensors": {"rays_per_sector": 2.5}})");
    CHECK(d.json_path == "/sensors/rays_per_sector");
  }
  SECTION("a document that is not an object") {
    const auto d = only_error("[1, 2]");
    CHECK(d.json_path == "/");
  }
}

TEST_CASE("every error of a file is reported, not only the first", "[scenario]") {
  const ScenarioLoad load = parse(R"({"start": {"x": true, "y": 2}, "target": [10], "colour": 1})");
  REQUIRE_FALSE(load.scenario);
  REQUIRE(load.diagnostics.size() == 3);
  CHECK(load.diagnostics[0].json_path == "/start/x");
  CHECK(load.diagnostics[1].json_path == "/target");
  CHECK(load.diagnostics[2].json_path == "/colour");
}

TEST_CASE("JSON syntax errors give the position of the defect", "[scenario]") {
  const auto d = only_error("{\n  \"start\": {\"x\": 1,, \"y\": 2}\n}");
  CHECK(d.line == 2);
  CHECK(d.column == 20);
  CHECK(d.message.rfind("invalid JSON: ", 0) == 0);
  CHECK(d.source_line == "  \"start\": {\"x\": 1,, \"y\": 2}");

  const auto empty = only_error("");
  CHECK(empty.line == 1);
  CHECK(empty.message.find("invalid JSON") != std::string::npos);

  const auto huge_number = only_error(R"({"start": {"x": 1e400, "y": 2}, "target": [1, 2]})");
  CHECK(huge_number.message.find("invalid JSON") != std::string::npos);
}

TEST_CASE("load_scenario reports unreadable files by name", "[scenario]") {
  const fs::path dir = fs::temp_directory_path() / "fuzzynav_test_scenario_files";
  fs::remove_all(dir);
  fs::create_directories(dir);
  SECTION("missing") {
    const ScenarioLoad load = load_scenario(dir / "nope.json");
    REQUIRE(load.diagnostics.size() == 1);
    CHECK(load.diagnostics[0].file == (dir / "nope.json").string());
    CHECK(load.diagnostics[0].message == "cannot open the scenario");
  }
  SECTION("a directory") {
    const ScenarioLoad load = load_scenario(dir);
    REQUIRE(load.diagnostics.size() == 1);
    CHECK(load.diagnostics[0].message.find("directory") != std::string::npos);
  }
  SECTION("a good file; its relative paths resolve against its folder") {
    std::ofstream(dir / "s.json") << R"({"start": {"x": 0, "y": 0}, "target": [1, 0], "rulebase": "r.fll"})";
    const ScenarioLoad load = load_scenario(dir / "s.json");
    REQUIRE(load.diagnostics.empty());
    CHECK(fs::path(load.scenario->rulebase) == (fs::absolute(dir) / "r.fll").lexically_normal());
  }
}

namespace {
// The schema node a JSON value of the dump should match, following $ref and picking the oneOf
// alternative that fits (objects by their "type" constant, else by JSON type).
const nlohmann::json& resolve(const nlohmann::json& schema, const nlohmann::json& node) {
  if (node.contains("$ref")) {
    const std::string ref = node["$ref"].get<std::string>();  // "#/$defs/name"
    return resolve(schema, schema["$defs"][ref.substr(ref.rfind('/') + 1)]);
  }
  return node;
}

void compare_with_schema(const nlohmann::json& schema, const nlohmann::json& node,
                         const nlohmann::json& value, const std::string& path) {
  INFO(path);
  const nlohmann::json& rule = resolve(schema, node);
  if (rule.contains("oneOf")) {
    for (const nlohmann::json& alternative : rule["oneOf"]) {
      const nlohmann::json& a = resolve(schema, alternative);
      const bool object = a.value("type", "") == "object";
      if (object != value.is_object()) continue;
      if (object && a["properties"].contains("type") &&
          a["properties"]["type"]["const"] != value.value("type", std::string()))
        continue;
      compare_with_schema(schema, a, value, path);
      return;
    }
    FAIL("no oneOf alternative fits " << value.dump());
  }
  if (value.is_object() && rule.contains("properties")) {
    std::set<std::string> schema_keys, dump_keys;
    for (const auto& [key, unused] : rule["properties"].items())
      if (key != "$schema") schema_keys.insert(key);
    for (const auto& [key, unused] : value.items()) dump_keys.insert(key);
    CHECK(dump_keys == schema_keys);
    for (const auto& [key, child] : value.items())
      if (rule["properties"].contains(key))
        compare_with_schema(schema, rule["properties"][key], child, path + "/" + key);
  } else if (value.is_array() && rule.contains("items")) {
    for (std::size_t i = 0; i < value.size(); ++i)
      compare_with_schema(schema, rule["items"], value[i], path + "/" + std::to_string(i));
  }
}
}  // namespace

TEST_CASE("the JSON Schema describes exactly the members the writer writes", "[scenario][schema]") {
  std::ifstream in(fs::path(FUZZYNAV_SOURCE_DIR) / "docs" / "scenario.schema.json");
  REQUIRE(in);
  const nlohmann::json schema = nlohmann::json::parse(in);
  const ScenarioLoad load = parse(R"({
    "start": {"x": 0, "y": 0}, "target": [5, 0],
    "walls": [[[0, -1], [10, -1]]],
    "obstacles": [{"type": "rectangle", "center": [3, 0], "size": [0.4, 0.2]},
                  {"type": "circle", "center": [4, 0.5], "radius": 0.1},
                  {"type": "polygon", "points": [[6, 0], [7, 0], [6.5, 0.5]]}],
    "zones": [{"polygon": [[2, -1], [4, -1], [4, 1]], "mu": 0.4}]
  })");
  REQUIRE(load.scenario);
  compare_with_schema(schema, schema, nlohmann::json::parse(to_json_text(*load.scenario)), "");
}

TEST_CASE("absurdly deep nesting is refused before parsing", "[scenario][limits]") {
  // 100 000 nested arrays in the free "metadata" would exhaust the stack of a recursive parser
  // or writer; the reader stops at the 65th level.
  const std::string deep = "{\"start\": {\"x\": 0, \"y\": 0}, \"target\": [1, 1],\n \"metadata\": {\"a\": " +
                           std::string(100000, '[') + std::string(100000, ']') + "}}";
  const auto d = only_error(deep);
  CHECK(d.message.find("nested deeper than 64") != std::string::npos);
  CHECK(d.line == 2);
  // The 65th level: the document (1), "metadata" (2), then the 63rd "[" (the first is at column 20).
  CHECK(d.column == 20 + 62);
  // Brackets inside strings do not count.
  const ScenarioLoad fine = parse("{\"name\": \"" + std::string(1000, '[') +
                                  "\", \"start\": {\"x\": 0, \"y\": 0}, \"target\": [1, 1]}");
  CHECK(fine.scenario);
}

TEST_CASE("bad input of every kind is a diagnostic, never a crash", "[scenario][limits]") {
  const std::string binary("\x00\xff\xfe{\x01\x02", 6);
  for (
      const std::string& text :
      {binary, std::string(R"({"start": {"x": 0, "y": 0}, "target": [1, )"), std::string(R"({"start": NaN})"),
       std::string(R"({"start": {"x": 0, "y": 0}, "target": [1, 1], "sensors": {"rays_per_sector": 1e30}})"),
       std::string(R"({"start": {"x": 0, "y": 0}, "target": [1, 1], "sensors": {"seed": -1}})"),
       std::string(R"({"start": {"x": 0, "y": 0}, "target": [1e7, 1]})"),
       std::string(R"({"start": {"x": 0, "y": 0}, "target": [1, 1], "timing": {"physics_step": 0}})"),
       std::string(
           R"({"start": {"x": 0, "y": 0}, "target": [1, 1], "obstacles": [{"type": "rectangle", "center": [0, 0], "size": [0, 1]}]})"),
       std::string(R"({"start": {"x": 0, "y": 0}, "target": [1, 1], "walls": [[[0, 0], [0, 0]]]})"),
       std::string(R"({"start": {"x": 0, "y": 0}, "target": [1, 1], "obstacles": [{"center": [0, 0]}]})")}) {
    INFO(text);
    const ScenarioLoad load = parse(text);
    CHECK_FALSE(load.scenario);
    REQUIRE_FALSE(load.diagnostics.empty());
    CHECK(load.diagnostics[0].file == "test.json");
    CHECK(load.diagnostics[0].line >= 1);
    CHECK_FALSE(load.diagnostics[0].message.empty());
  }
  // A UTF-8 byte-order mark is accepted.
  CHECK(parse("\xEF\xBB\xBF" + std::string(kMinimal)).scenario);
}
