// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's headline as a tested calibration (issue 18, docs/results.md "Calibration"):
// scenarios/vehicles/robulab10_calibrated.json differs from robulab10.json in tire B values only,
// and with it the labyrinth gives the paper's dynamic / kinematic trip-time ratio.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;
namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return nlohmann::json::parse(text.str());
}

// The file without what a calibration may change: the tire B entries and the notes and name
// that say it is calibrated.
nlohmann::json without_b_and_notes(nlohmann::json j) {
  std::function<void(nlohmann::json&)> strip = [&](nlohmann::json& node) {
    if (!node.is_object()) return;
    node.erase("note");
    node.erase("name");
    for (auto& [key, value] : node.items()) strip(value);
  };
  for (const char* part : {"longitudinal", "lateral", "aligning"}) j["tire"][part].erase("B");
  strip(j);
  return j;
}

}  // namespace

TEST_CASE("calibration: the calibrated vehicle differs from Table A1's in tire B only",
          "[cli][calibration]") {
  const auto table_a1 = read_json("scenarios/vehicles/robulab10.json");
  const auto calibrated = read_json("scenarios/vehicles/robulab10_calibrated.json");
  CHECK(without_b_and_notes(calibrated) == without_b_and_notes(table_a1));
  CHECK(calibrated["tire"]["longitudinal"]["B"]["value"] != table_a1["tire"]["longitudinal"]["B"]["value"]);
  CHECK(calibrated["tire"]["longitudinal"]["B"]["note"].get<std::string>().find("FITTED, not measured") == 0);
  CHECK(calibrated["note"].get<std::string>().find("FITTED (not measured)") != std::string::npos);
}

TEST_CASE("calibration: the labyrinth gives the paper's trip-time ratio with the calibrated vehicle",
          "[cli][calibration]") {
  const fs::path out = fuzzynav::test::fresh_directory("calibration", "labyrinth");
  const auto r = run_fuzzynav({"compare", "scenarios/paper_labyrinth.json", "--vehicle",
                               "scenarios/vehicles/robulab10_calibrated.json", "-o", out.string(), "--json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto comparison = nlohmann::json::parse(r.out);
  const auto& k = comparison["kinematic"];
  const auto& d = comparison["dynamic"];
  CHECK(k["end_reason"] == "goal_reached");
  CHECK(d["end_reason"] == "goal_reached");
  CHECK(k["collisions"] == 0);
  CHECK(d["collisions"] == 0);
  // Fitted to 39 s / 46 s = 0.848 (measured 0.850 when it was fitted); the tolerance,
  // +-0.05, allows for a change in the model or navigator that moves both trips a little.
  const double ratio = d["trip_time_s"].get<double>() / k["trip_time_s"].get<double>();
  CHECK(ratio == Approx(0.85).margin(0.05));
  // With Table A1's tires the two trip times are equal (docs/results.md): the calibration is what
  // makes the kinematic robot slower.
  const auto table_a1 =
      run_fuzzynav({"compare", "scenarios/paper_labyrinth.json", "-o", (out / "a1").string(), "--json"});
  REQUIRE(table_a1.exit_code == 0);
  const auto plain = nlohmann::json::parse(table_a1.out);
  CHECK(plain["dynamic"]["trip_time_s"].get<double>() / plain["kinematic"]["trip_time_s"].get<double>() ==
        Approx(1.0).margin(0.02));
}
