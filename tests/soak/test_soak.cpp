// SPDX-License-Identifier: GPL-3.0-or-later
// The soak test (issue 10, numerical safety): many closed-loop runs over randomised worlds,
// asserting that none diverges, that the robot never sinks into a wall beyond the documented
// tolerance and that speeds stay bounded.
//
// Worlds: FUZZYNAV_SOAK_WORLDS (default 200) generated worlds, the three generators in turn
// (maze, barn, room; sim/generate_world.hpp) with a random seed and random sizes, plus
// FUZZYNAV_SOAK_SHIPPED (default 25) variations of the shipped scenarios (scenarios/*.json: the
// paper's worlds, with their slope and friction zones). Every world is then varied at random:
// floor friction mu in [0.2, 1.0] (zones scaled with it, as --mu does), a tilted floor, sensor
// and localisation noise, a moved start pose, and both controllers, alternately.
// FUZZYNAV_SOAK_SEED (default 1) changes the draw.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dsl/rulebase.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "sim/generate_world.hpp"
#include "sim/run.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"
#include "vehicle/params.hpp"
#include "vehicle/params_json.hpp"

namespace fs = std::filesystem;
using namespace fuzzynav;

namespace {

long environment_number(const char* name, long fallback) {
  const char* text = std::getenv(name);
  if (!text || !*text) return fallback;
  return std::strtol(text, nullptr, 10);
}

std::vector<fs::path> shipped_scenarios() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fs::path(FUZZYNAV_SOURCE_DIR) / "scenarios"))
    if (entry.is_regular_file() && entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

struct Base {
  std::string name;
  sim::Scenario scenario;
  vehicle::Params vehicle;
};

struct Navigator {
  fuzzy::EngineModel model;
  std::unique_ptr<fuzzy::Evaluator> evaluator;
  std::unique_ptr<nav::Navigator> navigation;
};

// One randomised world made from `base`.
sim::Scenario vary(const sim::Scenario& base, const vehicle::Params& vehicle, std::mt19937_64& random,
                   int index, std::string& description) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  sim::Scenario s = base;
  const double mu = 0.2 + 0.8 * unit(random);
  sim::apply_mu_override(s, mu);
  // Tilted floors on two worlds out of three, at most 0.15 rad (8.6 degrees): below the lowest
  // friction's holding angle (atan 0.2 = 0.197 rad), so the robot can always hold and climb.
  if (index % 3 != 0) {
    s.ground.slope = 0.15 * unit(random);
    s.ground.slope_direction = 2.0 * 3.141592653589793 * unit(random);
  }
  s.sensors.noise_sigma = 0.05 * unit(random);
  s.sensors.seed = random();
  s.localisation.position_sigma = 0.02 * unit(random);
  s.localisation.heading_sigma = 0.02 * unit(random);
  s.localisation.speed_sigma = 0.05 * unit(random);
  s.localisation.seed = random();
  s.controller = index % 2 == 0 ? sim::ControllerKind::Dynamic : sim::ControllerKind::Kinematic;
  // Runs long enough for corners and walls, short enough for 200 of them in a test; a robot
  // that is stuck keeps trying (pushing on walls is where contacts are hardest on the numerics).
  s.timing.time_limit = std::min(s.timing.time_limit, 30.0);
  s.stuck.enabled = false;

  // A start pose moved by up to 0.3 m and turned by up to 90 degrees, where the footprint is
  // free of the world by 5 cm (else the next draw; the shipped start after 20 tries).
  const sim::World world(s);
  sim::Footprint margin = sim::footprint_of(vehicle);
  margin.front += 0.05;
  margin.rear += 0.05;
  margin.half_width += 0.05;
  std::vector<sim::Contact> contacts;
  for (int attempt = 0; attempt < 20; ++attempt) {
    sim::StartPose start = base.start;
    start.x += 0.6 * (unit(random) - 0.5);
    start.y += 0.6 * (unit(random) - 0.5);
    start.heading += 3.141592653589793 * (unit(random) - 0.5);
    world.contacts(start.pose(), margin, contacts);
    if (contacts.empty()) {
      s.start = start;
      break;
    }
  }
  std::ostringstream text;
  text << "mu " << mu << ", slope " << s.ground.slope << " towards " << s.ground.slope_direction
       << ", sensor noise " << s.sensors.noise_sigma << ", " << sim::name_of(s.controller) << ", start ("
       << s.start.x << ", " << s.start.y << ", " << s.start.heading << ")";
  description = text.str();
  return s;
}

}  // namespace

TEST_CASE("randomised worlds never diverge, never sink into walls, keep speeds bounded", "[soak]") {
  const long worlds = environment_number("FUZZYNAV_SOAK_WORLDS", 200);
  const auto seed = static_cast<std::uint64_t>(environment_number("FUZZYNAV_SOAK_SEED", 1));
  REQUIRE(worlds >= 1);

  const long shipped_worlds = environment_number("FUZZYNAV_SOAK_SHIPPED", 25);
  REQUIRE(shipped_worlds >= 0);

  std::map<std::string, Navigator> navigators;  // by rulebase path
  auto navigator_for = [&](const std::string& rulebase_path) -> const Navigator& {
    if (!navigators.count(rulebase_path)) {
      dsl::LoadResult rulebase = dsl::load_rulebase(rulebase_path);
      INFO(rulebase_path << ": " << dsl::format(rulebase.diagnostics));
      REQUIRE(rulebase.model);
      Navigator n;
      n.model = *rulebase.model;
      n.evaluator = fuzzy::make_evaluator("native", n.model);
      nav::NavigatorBind bound = nav::bind_navigator(nav::paper_navigator(), n.model, rulebase_path);
      REQUIRE(bound.navigator);
      n.navigation = std::make_unique<nav::Navigator>(std::move(*bound.navigator));
      navigators.emplace(rulebase_path, std::move(n));
    }
    return navigators.at(rulebase_path);
  };

  std::vector<Base> shipped;
  for (const fs::path& file : shipped_scenarios()) {
    const sim::ScenarioLoad load = sim::load_scenario(file);
    INFO(file.string() << ": " << dsl::format(load.diagnostics));
    REQUIRE(load.scenario);
    Base base{file.filename().string(), *load.scenario, vehicle::table_a1()};
    if (!base.scenario.vehicle.empty()) {
      const vehicle::ParamsLoad params = vehicle::load_params_file(base.scenario.vehicle);
      REQUIRE(params.ok());
      base.vehicle = *params.params;
    }
    base.vehicle.time_step = base.scenario.timing.physics_step;
    shipped.push_back(std::move(base));
  }
  REQUIRE(shipped.size() >= 5);

  // Generated worlds run the shipped robot and navigator (a generated scenario names neither).
  const std::string shipped_rulebase =
      (fs::path(FUZZYNAV_SOURCE_DIR) / "rulebases" / "rodic_mester.fll").string();
  const vehicle::ParamsLoad robot =
      vehicle::load_params_file(fs::path(FUZZYNAV_SOURCE_DIR) / "scenarios" / "vehicles" / "robulab10.json");
  REQUIRE(robot.ok());

  std::mt19937_64 random(seed);
  std::map<std::string, int> end_reasons;
  double deepest = 0.0, fastest = 0.0, fastest_turn = 0.0, fastest_wheel = 0.0, largest_energy = 0.0;
  long collisions = 0, undefined_navigation = 0;
  std::map<std::string, int> worlds_by_kind;
  const long total = worlds + shipped_worlds;
  for (long w = 0; w < total; ++w) {
    Base generated_base;
    const Base* base = nullptr;
    if (w < worlds) {
      // The generators in turn, each with a random seed and random sizes inside its limits.
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      sim::GeneratorRequest request;
      request.kind = std::array{sim::GeneratorKind::Maze, sim::GeneratorKind::Barn,
                                sim::GeneratorKind::Room}[static_cast<std::size_t>(w) % 3];
      request.seed = random() % 1000000;
      request.footprint = sim::footprint_of(*robot.params);
      const auto cells = [&](int low, int high) {
        return double(low + static_cast<int>(random() % (high - low + 1)));
      };
      switch (request.kind) {
        case sim::GeneratorKind::Maze:
          request.settings = {{"rows", cells(2, 5)}, {"cols", cells(2, 5)}, {"braid", unit(random)}};
          break;
        case sim::GeneratorKind::Barn:
          request.settings = {
              {"rows", cells(12, 24)}, {"cols", cells(12, 24)}, {"fill", 0.30 + 0.15 * unit(random)}};
          break;
        case sim::GeneratorKind::Room:
          request.settings = {{"count", cells(2, 12)}};
          break;
      }
      sim::GeneratedWorld generated;
      try {
        generated = sim::generate_world(request);
      } catch (const sim::GeneratorError& e) {
        FAIL("generator " << sim::name_of(request.kind) << " seed " << request.seed << ": " << e.what());
      }
      generated_base.name = std::string(sim::name_of(request.kind)) + " seed " + std::to_string(request.seed);
      generated_base.scenario = std::move(generated.scenario);
      generated_base.scenario.rulebase = shipped_rulebase;
      generated_base.vehicle = *robot.params;
      generated_base.vehicle.time_step = generated_base.scenario.timing.physics_step;
      base = &generated_base;
      ++worlds_by_kind[std::string(sim::name_of(request.kind))];
    } else {
      base = &shipped[static_cast<std::size_t>(w - worlds) % shipped.size()];
      ++worlds_by_kind["shipped"];
    }
    std::string description;
    const sim::Scenario scenario =
        vary(base->scenario, base->vehicle, random, static_cast<int>(w), description);
    if (const char* dump = std::getenv("FUZZYNAV_SOAK_DUMP"); dump && std::to_string(w) == dump) {
      std::ofstream(fs::temp_directory_path() / "soak_world.json") << sim::to_json_text(scenario);
    }
    const sim::World world(scenario);
    const Navigator& navigator = navigator_for(scenario.rulebase);
    sim::RunSetup setup;
    setup.scenario = &scenario;
    setup.world = &world;
    setup.vehicle = &base->vehicle;
    setup.navigator = navigator.evaluator.get();
    setup.navigation = navigator.navigation.get();
    const sim::RunResult result = sim::run(setup);
    const sim::Metrics& m = result.metrics;
    INFO("world " << w << ": " << base->name << ", " << description << " -> " << sim::name_of(m.end_reason)
                  << " at " << m.sim_time_s << " s");

    // No divergence: the loop's own check of every state (end_reason "diverged").
    CHECK(m.end_reason != sim::EndReason::Diverged);
    INFO("diverged: " << m.diverged_variable << " at " << m.diverged_time_s);
    CHECK(m.controller_faults == 0);

    // Penetration. After each contact the impact response leaves at most half of the vehicle's
    // penetration_tolerance (docs/model.md, Impacts); the depth measured is the one found before
    // that response, after one more physics step, in which the footprint moves by at most
    // (|u| + |r| R) dt: |u| <= 3.5 m/s and |r| <= 2.5 rad/s (the bounds checked below) and the
    // footprint's bounding radius R < 0.36 m give under 4.5 m/s.
    const double dt = scenario.timing.physics_step;
    const double penetration_bound = 0.5 * base->vehicle.penetration_tolerance + 4.5 * dt;
    CHECK(m.max_penetration_m <= penetration_bound);

    // Bounded speeds. The navigator asks for at most 3 m/s (the `speed` output's range) and
    // +-2 rad/s (`yawrate`); the bounds allow the controllers' overshoot and a downhill slope:
    // 3.5 m/s forward. A wheel at 3.5 m/s turns at 70 rad/s (r_t = 0.05 m); spinning on a
    // slippery floor may turn it faster, up to the servo's command: 150 rad/s bounds that.
    // The yaw rate is bounded through the kinetic energy, not by the navigator's 2 rad/s: an
    // impact may turn sliding into spinning (seen: a robot sliding sideways at 1.16 m/s on a
    // tilted floor at mu 0.22 hits a wall at a corner of its footprint and leaves at 3.35 rad/s,
    // its kinetic energy falling from 16.9 J to 12.1 J), but it never adds energy (restitution
    // <= 1, friction dissipates). So every row's kinetic energy stays below that of the fastest
    // free motion, 3.5 m/s and 2.5 rad/s, plus what a 0.15 rad slope can add over the world:
    // m g sin(0.15) times 15 m (the longest straight fall in these worlds is shorter).
    const vehicle::Params& v = base->vehicle;
    const double energy_bound = 0.5 * v.mass * 3.5 * 3.5 + 0.5 * v.yaw_inertia * 2.5 * 2.5 +
                                v.mass * v.gravity * std::sin(0.15) * 15.0;
    CHECK(m.max_speed_mps <= 3.5);
    for (const sim::TraceRow& row : result.trace) {
      CHECK(std::isfinite(row.x));
      CHECK(std::isfinite(row.y));
      CHECK(std::abs(row.speed) <= 3.5);
      const double kinetic_energy =
          0.5 * v.mass * (row.speed * row.speed + row.lateral_speed * row.lateral_speed) +
          0.5 * v.yaw_inertia * row.yaw_rate * row.yaw_rate;
      CHECK(kinetic_energy <= energy_bound);
      CHECK(std::abs(row.omega_right) <= 150.0);
      CHECK(std::abs(row.omega_left) <= 150.0);
      largest_energy = std::max(largest_energy, kinetic_energy);
      fastest_turn = std::max(fastest_turn, std::abs(row.yaw_rate));
      fastest_wheel = std::max({fastest_wheel, std::abs(row.omega_right), std::abs(row.omega_left)});
    }
    ++end_reasons[std::string(sim::name_of(m.end_reason))];
    deepest = std::max(deepest, m.max_penetration_m);
    fastest = std::max(fastest, m.max_speed_mps);
    collisions += m.collisions;
    undefined_navigation += m.navigator_undefined;
  }
  std::ostringstream summary;
  summary << total << " worlds (seed " << seed << "):";
  for (const auto& [kind, n] : worlds_by_kind) summary << " " << kind << " " << n;
  summary << ";";
  for (const auto& [reason, n] : end_reasons) summary << " " << reason << " " << n;
  summary << "; deepest penetration " << deepest * 1e3 << " mm, fastest " << fastest << " m/s, "
          << fastest_turn << " rad/s, wheels " << fastest_wheel << " rad/s, kinetic energy " << largest_energy
          << " J; " << collisions << " collisions, " << undefined_navigation
          << " navigation periods with an undefined output";
  WARN(summary.str());  // shown in the test log: the figures of docs/reliability.md
}
