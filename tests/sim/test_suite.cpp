// SPDX-License-Identifier: GPL-3.0-or-later
// The suite reader: what a suite holds, every error at its JSON path, line and column, and the
// expansion into worlds (the same whatever the thread count); the shipped suites.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/suite.hpp"

using namespace fuzzynav::sim;
namespace fs = std::filesystem;

namespace {

SuiteLoad parse(const std::string& text) { return parse_suite(text, "s.json", "/base"); }

// The first diagnostic, formatted "s.json:LINE:COL: error: MESSAGE (at PATH)" for compact checks.
std::string first_error(const std::string& text) {
  const SuiteLoad load = parse(text);
  if (load.diagnostics.empty()) return "no error";
  const fuzzynav::dsl::Diagnostic& d = load.diagnostics.front();
  return d.file + ":" + std::to_string(d.line) + ":" + std::to_string(d.column) + ": " + d.message + " (at " +
         d.json_path + ")";
}

const char* kValid = R"({
  "name": "mini",
  "rulebase": "rb.fll",
  "mu": [0.6],
  "groups": [
    {"name": "m", "generator": "maze", "difficulty": "easy", "settings": {"rows": 2, "cols": 3}, "seeds": [4, 9]},
    {"name": "r", "generator": "room", "seeds": {"first": 10, "count": 3}},
    {"name": "file", "scenario": "../x.json"}
  ]
})";

}  // namespace

TEST_CASE("suite: a valid suite and its defaults", "[suite]") {
  const SuiteLoad load = parse(kValid);
  REQUIRE(load.diagnostics.empty());
  REQUIRE(load.suite);
  const Suite& s = *load.suite;
  CHECK(s.name == "mini");
  CHECK(s.rulebase == "/base/rb.fll");
  CHECK(s.vehicle.empty());
  CHECK(s.controllers == std::vector<std::string>{"kinematic", "dynamic"});
  CHECK(s.mu == std::vector<double>{0.6});
  CHECK(s.nominal_speed == kNominalSpeed);
  REQUIRE(s.groups.size() == 3);
  CHECK(s.groups[0].generator == GeneratorKind::Maze);
  CHECK(s.groups[0].difficulty == "easy");
  CHECK(s.groups[0].settings == std::vector<std::pair<std::string, double>>{{"rows", 2}, {"cols", 3}});
  CHECK(s.groups[1].seeds == std::vector<std::uint64_t>{10, 11, 12});
  CHECK(s.groups[1].difficulty == "unrated");
  CHECK(s.groups[2].scenario == "/x.json");
  CHECK(s.world_count() == 6);
  CHECK(suite_world_ids(s) == std::vector<std::string>{"m/4", "m/9", "r/10", "r/11", "r/12", "file"});
}

TEST_CASE("suite: errors name the line, the column and the JSON path", "[suite]") {
  // A missing member is reported at its object.
  CHECK(first_error(R"({"groups": [{"name": "a", "generator": "maze"}]})") ==
        "s.json:1:13: missing member \"seeds\" (at /groups/0/seeds)");
  // An unknown member at its name (reported before the members it may have been meant as).
  CHECK(first_error(R"({"groups": [{"name": "a", "generator": "maze", "seed": [1]}]})") ==
        "s.json:1:48: unknown member \"seed\"; did you mean \"seeds\"? (at /groups/0/seed)");
  CHECK(first_error(
            "{\"groups\": [\n  {\"name\": \"a\", \"generator\": \"maze\", \"seeds\": [1], \"seed\": 2}]}") ==
        "s.json:2:52: unknown member \"seed\"; did you mean \"seeds\"? (at /groups/0/seed)");
  CHECK(first_error(R"({"groups": [{"name": "a", "generator": "maez", "seeds": [1]}]})") ==
        "s.json:1:40: unknown generator \"maez\": expected one of \"maze\", \"barn\", \"room\"; did you mean "
        "\"maze\"? (at /groups/0/generator)");
  CHECK(first_error(
            R"({"groups": [{"name": "a", "generator": "barn", "settings": {"fill": 1.5}, "seeds": [1]}]})") ==
        "s.json:1:69: setting \"fill\" must be in [0, 0.95], got 1.5 (at /groups/0/settings/fill)");
  CHECK(first_error(
            R"({"groups": [{"name": "a", "generator": "barn", "settings": {"fil": 0.5}, "seeds": [1]}]})") ==
        "s.json:1:61: the barn generator has no setting \"fil\"; did you mean \"fill\"? (at "
        "/groups/0/settings/fil)");
  CHECK(first_error(
            R"({"groups": [{"name": "a", "generator": "maze", "settings": {"rows": 2.5}, "seeds": [1]}]})")
            .find("a whole number") != std::string::npos);
  CHECK(first_error(R"({"groups": [{"name": "a", "generator": "maze", "seeds": [1, 2, 1]}]})") ==
        "s.json:1:64: seed 1 is listed twice (at /groups/0/seeds/2)");
  CHECK(first_error(R"({"groups": [{"name": "a", "generator": "maze", "seeds": [-1]}]})") ==
        "s.json:1:58: expected a seed (a whole number >= 0), found a number (-1) (at /groups/0/seeds/0)");
  CHECK(first_error(R"({"groups": [{"name": "a", "generator": "maze", "seeds": {"first": 1, "count": 0}}]})")
            .find("(at /groups/0/seeds/count)") != std::string::npos);
  CHECK(
      first_error(R"({"groups": [{"name": "a", "scenario": "x.json", "generator": "maze"}]})") ==
      "s.json:1:13: a group has either \"generator\" (with \"seeds\") or \"scenario\" (a file), not both (at "
      "/groups/0)");
  CHECK(first_error(R"({"groups": [{"name": "a", "scenario": "x.json", "seeds": [1]}]})") ==
        "s.json:1:49: \"seeds\" belongs to generated groups, not to a scenario file (at /groups/0/seeds)");
  CHECK(first_error(
            R"({"groups": [{"name": "a", "scenario": "x.json"}, {"name": "a", "scenario": "y.json"}]})") ==
        "s.json:1:59: another group is also named \"a\" (at /groups/1/name)");
  CHECK(first_error(R"({"groups": [{"name": "a/b", "scenario": "x.json"}]})").find("a name must be") !=
        std::string::npos);
  CHECK(first_error(R"({"mu": [0.5, 0], "groups": [{"name": "a", "scenario": "x.json"}]})") ==
        "s.json:1:14: expected a friction coefficient in (0, 2], found a number (0) (at /mu/1)");
  CHECK(first_error(R"({"controllers": ["dynamic", "pid"], "groups": [{"name": "a", "scenario": "x"}]})") ==
        "s.json:1:29: unknown controller \"pid\": expected \"kinematic\" or \"dynamic\" (at /controllers/1)");
  CHECK(first_error(R"({"groups": []})") == "s.json:1:12: a suite needs at least one group (at /groups)");
  CHECK(first_error(R"({"group": []})").find("unknown member \"group\"; did you mean \"groups\"?") !=
        std::string::npos);
  CHECK(first_error("{\"groups\": [\n  {\"name\": \"a\",, }]}").find("s.json:2:16: invalid JSON") == 0);
  CHECK(first_error("[1]") == "s.json:1:1: a suite must be a JSON object, found an array (at )");
  CHECK(first_error(std::string(100, '[') + std::string(100, ']')).find("nested deeper than") !=
        std::string::npos);
  // All errors at once.
  CHECK(parse(R"({"mu": [3], "groups": [{"name": "", "scenario": 5}]})").diagnostics.size() == 3);
}

TEST_CASE("suite: a suite file that cannot be read is one clear error", "[suite]") {
  const SuiteLoad missing = load_suite("/nonexistent/suite.json");
  REQUIRE(missing.diagnostics.size() == 1);
  CHECK(missing.diagnostics[0].file == "/nonexistent/suite.json");
  CHECK(missing.diagnostics[0].message == "cannot open the suite file");
  const SuiteLoad folder = load_suite(fs::path(FUZZYNAV_SOURCE_DIR) / "scenarios");
  REQUIRE(folder.diagnostics.size() == 1);
  CHECK(folder.diagnostics[0].message.find("directory") != std::string::npos);
}

TEST_CASE("suite: expansion gives the same worlds whatever the thread count", "[suite]") {
  const SuiteLoad load = parse(R"({"groups": [
    {"name": "m", "generator": "maze", "settings": {"rows": 2, "cols": 2}, "seeds": [1, 2, 3]},
    {"name": "b", "generator": "barn", "settings": {"rows": 8, "cols": 8}, "seeds": [1, 2]},
    {"name": "r", "generator": "room", "settings": {"count": 3}, "seeds": [5]}]})");
  REQUIRE(load.suite);
  const SuiteWorlds one = expand_suite(*load.suite, Footprint{}, 1);
  const SuiteWorlds three = expand_suite(*load.suite, Footprint{}, 3);
  REQUIRE(one.diagnostics.empty());
  REQUIRE(one.worlds.size() == 6);
  REQUIRE(three.worlds.size() == 6);
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(one.worlds[i].index == i);
    CHECK(one.worlds[i].id == three.worlds[i].id);
    CHECK(to_json_text(one.worlds[i].scenario) == to_json_text(three.worlds[i].scenario));
    CHECK(one.worlds[i].optimal_path_length_m == three.worlds[i].optimal_path_length_m);
    CHECK(one.worlds[i].optimal_path_length_m > 0.0);
  }
  CHECK(one.worlds[4].id == "b/2");
  CHECK(one.worlds[4].generator == "barn");
  CHECK(one.worlds[4].seed == 2u);
  // Only the wanted ones.
  const std::vector<std::string> wanted{"r/5", "m/2"};
  const SuiteWorlds some = expand_suite(*load.suite, Footprint{}, 2, &wanted);
  REQUIRE(some.worlds.size() == 2);
  CHECK(some.worlds[0].id == "m/2");
  CHECK(some.worlds[0].index == 1);
  CHECK(some.worlds[1].id == "r/5");
}

TEST_CASE("suite: settings that conflict are refused by the reader, at the group's settings", "[suite]") {
  // Each setting is in range, together they cannot give a world: refused before any world is
  // generated (it used to surface only when the group's first world was made).
  const SuiteLoad load = parse(R"({"groups": [
    {"name": "ok", "generator": "maze", "settings": {"rows": 2, "cols": 2}, "seeds": [1]},
    {"name": "narrow", "generator": "maze", "settings": {"corridor_width": 0.9}, "seeds": [1]},
    {"name": "sizes", "generator": "room", "settings": {"min_size": 2, "max_size": 1}, "seeds": [1]}]})");
  CHECK_FALSE(load.suite);
  REQUIRE(load.diagnostics.size() == 2);
  CHECK(load.diagnostics[0].json_path == "/groups/1/settings");
  CHECK(load.diagnostics[0].line == 3);
  CHECK(load.diagnostics[0].message.find("a maze's corridor_width (0.9 m) must be at least min_gap") == 0);
  CHECK(load.diagnostics[1].json_path == "/groups/2/settings");
  CHECK(load.diagnostics[1].message.find("a room's min_size (2 m) must not exceed max_size (1 m)") == 0);
}

TEST_CASE("suite: a world that cannot be made is reported, the others are made", "[suite]") {
  const SuiteLoad load = parse(R"({"groups": [
    {"name": "ok", "generator": "maze", "settings": {"rows": 2, "cols": 2}, "seeds": [1]},
    {"name": "gone", "scenario": "/nonexistent.json"}]})");
  REQUIRE(load.suite);
  const SuiteWorlds worlds = expand_suite(*load.suite, Footprint{}, 2);
  CHECK(worlds.worlds.size() == 1);
  REQUIRE(worlds.diagnostics.size() == 1);
  CHECK(worlds.diagnostics[0].file == "/nonexistent.json");
}

TEST_CASE("suite: the shipped suites load and hold what docs/benchmarks.md says", "[suite][shipped]") {
  const fs::path folder = fs::path(FUZZYNAV_SOURCE_DIR) / "scenarios" / "suites";
  const SuiteLoad smoke = load_suite(folder / "smoke.json");
  REQUIRE(smoke.diagnostics.empty());
  CHECK(smoke.suite->world_count() == 10);
  const SuiteLoad standard = load_suite(folder / "standard.json");
  REQUIRE(standard.diagnostics.empty());
  CHECK(standard.suite->world_count() >= 100);
  for (const Suite* s : {&*smoke.suite, &*standard.suite}) {
    CHECK(fs::exists(s->rulebase));
    CHECK(fs::exists(s->vehicle));
    for (const SuiteGroup& g : s->groups)
      if (!g.generator) CHECK(fs::exists(g.scenario));
  }
  // Every world of the smoke suite can be made.
  const SuiteWorlds worlds = expand_suite(*smoke.suite, Footprint{}, 2);
  CHECK(worlds.diagnostics.empty());
  CHECK(worlds.worlds.size() == 10);
}

TEST_CASE("suite: docs/suite.schema.json lists every generator setting with its default and limits",
          "[suite]") {
  std::ifstream in(fs::path(FUZZYNAV_SOURCE_DIR) / "docs" / "suite.schema.json");
  const nlohmann::json schema = nlohmann::json::parse(in);
  for (const auto& [name, kind] : generator_names()) {
    INFO(name);
    const nlohmann::json& properties = schema["$defs"][std::string(name) + "_settings"]["properties"];
    REQUIRE(properties.is_object());
    CHECK(properties.size() == generator_settings(kind).size());
    for (const GeneratorSetting& s : generator_settings(kind)) {
      INFO(s.name);
      const nlohmann::json& p = properties[std::string(s.name)];
      REQUIRE(p.is_object());
      CHECK(p["type"] == (s.integer ? "integer" : "number"));
      CHECK(p["default"].get<double>() == s.default_value);
      CHECK(p["minimum"].get<double>() == s.limits.min);
      CHECK(p["maximum"].get<double>() == s.limits.max);
    }
  }
}
