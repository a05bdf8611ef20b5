// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "vehicle/params.hpp"
#include "vehicle/params_json.hpp"

using namespace fuzzynav::vehicle;

namespace {
const std::string kVehicleFile = std::string(FUZZYNAV_SOURCE_DIR) + "/scenarios/vehicles/robulab10.json";

// The first diagnostic's JSON path, or "" if none.
std::string first_path(const ParamsLoad& load) {
  return load.diagnostics.empty() ? std::string() : load.diagnostics.front().json_path;
}

// The shipped vehicle file with one substring replaced (for the error tests).
std::string vehicle_text_with(const std::string& from, const std::string& to) {
  const ParamsLoad base = load_params_file(kVehicleFile);
  REQUIRE(base.ok());
  std::string text = params_to_json(*base.params, "test");
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  return text;
}
}  // namespace

TEST_CASE("Table A1 defaults are the paper's values", "[params]") {
  const Params p = table_a1();
  CHECK(p.wheel_radius == 0.05);
  CHECK(p.track == 0.360);
  CHECK(p.front_caster_distance == 0.215);
  CHECK(p.rear_caster_distance == 0.235);
  CHECK(p.axle_offset == 0.0);
  CHECK(p.mass == 20.0);
  CHECK(p.yaw_inertia == 0.6042);
  CHECK(p.drag_x == 1.36);
  CHECK(p.drag_y == 1.50);
  CHECK(p.rolling_resistance == 0.02);
  CHECK(p.body_friction == 0.75);
  CHECK(p.longitudinal.B == 0.0985);
  CHECK(p.lateral.C == 1.30);
  CHECK(p.longitudinal.D == 38.84);
  // E read as x 10^-5: the magic formula's E must be of order 1 or less.
  CHECK(std::abs(p.longitudinal.E) < 1.0);
  CHECK(validate(p).empty());
}

TEST_CASE("the load share makes mu * Fz equal D1 at the nominal friction", "[params]") {
  const Params p = table_a1();
  // PAPER-NOTES: D1 = 38.84 N = 0.75 * Fz. Table A1 prints D to 4 digits: 0.05 % agreement.
  CHECK(p.nominal_friction * static_powered_wheel_load(p) == Approx(p.longitudinal.D).epsilon(5e-4));
  CHECK(p.nominal_load == Approx(static_powered_wheel_load(p)).epsilon(5e-4));
}

TEST_CASE("the shipped vehicle file is Table A1", "[params][json]") {
  const ParamsLoad load = load_params_file(kVehicleFile);
  INFO(fuzzynav::common::format(load.diagnostics));
  REQUIRE(load.ok());
  // Written back, the file's values and the built-in defaults give the same document.
  CHECK(params_to_json(*load.params, "x") == params_to_json(table_a1(), "x"));
  CHECK(load.params->time_step == 0.001);                          // given as 1 ms
  CHECK(load.params->aligning.D == Approx(0.012).epsilon(1e-12));  // given as 12 N mm
}

TEST_CASE("a vehicle file round-trips through params_to_json", "[params][json]") {
  Params p = table_a1();
  p.mass = 31.5;
  p.integrator = Integrator::semi_implicit_euler;
  const ParamsLoad load = parse_params(params_to_json(p, "round trip"), "<memory>");
  REQUIRE(load.ok());
  CHECK(load.params->mass == 31.5);
  CHECK(load.params->integrator == Integrator::semi_implicit_euler);
}

TEST_CASE("units are converted to SI", "[params][json]") {
  const std::string text = vehicle_text_with("\"unit\": \"m\",\n      \"value\": 0.05\n",
                                             "\"unit\": \"mm\",\n      \"value\": 50\n");
  const ParamsLoad load = parse_params(text, "mm.json");
  REQUIRE(load.ok());
  CHECK(load.params->wheel_radius == Approx(0.05).epsilon(1e-15));
}

TEST_CASE("vehicle file errors name the JSON path", "[params][json]") {
  SECTION("zero mass") {
    const ParamsLoad load = parse_params(vehicle_text_with("\"value\": 20.0", "\"value\": 0.0"), "bad.json");
    CHECK_FALSE(load.ok());
    CHECK(first_path(load) == "/inertia/mass");
    CHECK(load.diagnostics.front().message.find("> 0") != std::string::npos);
  }
  SECTION("unknown key, with a suggestion") {
    const ParamsLoad load =
        parse_params(vehicle_text_with("\"wheel_radius\"", "\"wheel_radios\""), "bad.json");
    CHECK_FALSE(load.ok());
    bool unknown = false, missing = false;
    for (const auto& d : load.diagnostics) {
      if (d.json_path == "/geometry/wheel_radios" &&
          d.message.find("did you mean 'wheel_radius'") != std::string::npos)
        unknown = true;
      if (d.json_path == "/geometry/wheel_radius" && d.message.find("missing") != std::string::npos)
        missing = true;
    }
    CHECK(unknown);
    CHECK(missing);
  }
  SECTION("a unit of the wrong dimension") {
    const ParamsLoad load =
        parse_params(vehicle_text_with("\"unit\": \"kg\",", "\"unit\": \"m\","), "bad.json");
    CHECK_FALSE(load.ok());
    CHECK(first_path(load) == "/inertia/mass/unit");
  }
  SECTION("a value that is not a number") {
    const ParamsLoad load =
        parse_params(vehicle_text_with("\"value\": 20.0", "\"value\": \"20\""), "bad.json");
    CHECK_FALSE(load.ok());
    CHECK(first_path(load) == "/inertia/mass/value");
  }
  SECTION("an unknown integrator") {
    const ParamsLoad load =
        parse_params(vehicle_text_with("\"semi-implicit-euler\"", "\"euler\""), "bad.json");
    CHECK_FALSE(load.ok());
    CHECK(first_path(load) == "/integration/integrator");
  }
  SECTION("restitution above 1") {
    const ParamsLoad load =
        parse_params(vehicle_text_with("\"value\": 0.3\n", "\"value\": 1.5\n"), "bad.json");
    CHECK_FALSE(load.ok());
    CHECK(first_path(load) == "/impact/restitution");
  }
}

TEST_CASE("invalid JSON is reported at its line and column", "[params][json]") {
  const ParamsLoad load = parse_params("{\n  \"geometry\": {,\n}", "broken.json");
  REQUIRE(load.diagnostics.size() == 1);
  CHECK(load.diagnostics[0].line == 2);
  CHECK(load.diagnostics[0].column == 16);
  CHECK(load.diagnostics[0].file == "broken.json");
}

TEST_CASE("a missing vehicle file is an error naming it", "[params][json]") {
  const ParamsLoad load = load_params_file("/nonexistent/vehicle.json");
  CHECK_FALSE(load.ok());
  REQUIRE(load.diagnostics.size() == 1);
  CHECK(load.diagnostics[0].file == "/nonexistent/vehicle.json");
}

TEST_CASE("a number beyond double's range is an error, not a crash", "[params][json]") {
  const ParamsLoad load =
      parse_params("{\"inertia\": {\"mass\": {\"value\": 1e400, \"unit\": \"kg\"}}}", "huge.json");
  CHECK_FALSE(load.ok());
  REQUIRE(load.diagnostics.size() == 1);
  CHECK(load.diagnostics[0].message.find("1e400") != std::string::npos);
}

TEST_CASE("a vehicle file that is not an object is rejected at its root", "[params][json]") {
  const ParamsLoad load = parse_params("[1, 2]", "array.json");
  CHECK_FALSE(load.ok());
  REQUIRE(load.diagnostics.size() == 1);
  CHECK(load.diagnostics[0].json_path == "/");
}

TEST_CASE("vehicle errors name the line and column as well as the JSON path", "[params][json]") {
  // Positions counted by hand in the text below (1-based, in bytes).
  const std::string text =
      "{\n"
      "  \"geometry\": {\"wheel_radios\": 1,\n"
      "                \"track\": \"wide\"},\n"
      "  \"integration\": {\"integrator\": \"euler\"}\n"
      "}\n";
  const ParamsLoad load = parse_params(text, "v.json");
  CHECK_FALSE(load.ok());
  const auto find = [&](const std::string& path,
                        const std::string& words) -> const fuzzynav::common::Diagnostic* {
    for (const auto& d : load.diagnostics)
      if (d.json_path == path && d.message.find(words) != std::string::npos) return &d;
    return nullptr;
  };
  // An unknown key: at its name.
  const auto* unknown = find("/geometry/wheel_radios", "unknown key");
  REQUIRE(unknown);
  CHECK((unknown->file == "v.json" && unknown->line == 2 && unknown->column == 16));
  CHECK(unknown->source_line == "  \"geometry\": {\"wheel_radios\": 1,");
  // A value of the wrong kind: at the value.
  const auto* track = find("/geometry/track", "must be");
  REQUIRE(track);
  CHECK((track->line == 3 && track->column == 26));
  // A missing value: at the object that should hold it.
  const auto* missing = find("/geometry/axle_offset", "missing");
  REQUIRE(missing);
  CHECK((missing->line == 2 && missing->column == 15));
  // A missing group: at the document.
  const auto* no_inertia = find("/inertia/mass", "missing");
  REQUIRE(no_inertia);
  CHECK((no_inertia->line == 1 && no_inertia->column == 1));
  const auto* integrator = find("/integration/integrator", "rk4");
  REQUIRE(integrator);
  CHECK((integrator->line == 4 && integrator->column == 33));
  CHECK(fuzzynav::common::format(*integrator).rfind("v.json:4:33: error: ", 0) == 0);
}

TEST_CASE("an impossible value is reported at its number", "[params][json]") {
  const std::string text = vehicle_text_with("\"value\": 0.3\n", "\"value\": 1.5\n");
  const ParamsLoad load = parse_params(text, "bad.json");
  REQUIRE_FALSE(load.diagnostics.empty());
  CHECK(load.diagnostics[0].json_path == "/impact/restitution");
  const std::size_t at = text.find("1.5\n");
  const std::size_t line_start = text.rfind('\n', at) + 1;
  CHECK(load.diagnostics[0].line ==
        1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n')));
  CHECK(load.diagnostics[0].column == static_cast<int>(at - line_start) + 1);
}

TEST_CASE("a vehicle value nested beyond the JSON depth limit is refused before parsing", "[params][json]") {
  // 2 levels (document, "geometry") + 62 arrays = 64, the limit: parsed, then refused as a value.
  const auto nested = [](int depth) { return std::string(depth, '[') + std::string(depth, ']'); };
  const ParamsLoad at_limit =
      parse_params("{\"geometry\": {\"wheel_radius\": " + nested(62) + "}}", "v.json");
  REQUIRE_FALSE(at_limit.diagnostics.empty());
  CHECK(at_limit.diagnostics[0].message.find("nested") == std::string::npos);
  // One more level, or 100 000 (which overflowed the stack in dump() before): one error.
  for (const int depth : {63, 100'000}) {
    const ParamsLoad deep =
        parse_params("{\"geometry\": {\"wheel_radius\": " + nested(depth) + "}}", "v.json");
    REQUIRE(deep.diagnostics.size() == 1);
    CHECK(deep.diagnostics[0].message == "JSON nested deeper than 64 levels (the limit)");
    CHECK(deep.diagnostics[0].column == 30 + 63);  // the 63rd '[' opens level 65
  }
}
