// The soak test (issue 10, numerical safety): many closed-loop runs over randomised worlds,
// asserting that none diverges, that the robot never sinks into a wall beyond the documented
// tolerance and that speeds stay bounded.
//
// Worlds: the scenario generators of issue 9 are not in main yet, so the worlds are the shipped
// scenarios (scenarios/*.json) varied at random: start pose, floor friction mu in [0.2, 1.0]
// (the zones scaled with it, as --mu does), a tilted floor, sensor and localisation noise, and
// both controllers, alternately. FUZZYNAV_SOAK_WORLDS (default 200) and FUZZYNAV_SOAK_SEED
// (default 1) widen the sweep.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dsl/rulebase.hpp"
#include "fuzzy_engine/evaluator.hpp"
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
  sim::NavigatorBinding binding;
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

  std::vector<Base> bases;
  std::map<std::string, Navigator> navigators;  // by rulebase path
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
    if (!navigators.count(base.scenario.rulebase)) {
      dsl::LoadResult rulebase = dsl::load_rulebase(base.scenario.rulebase);
      REQUIRE(rulebase.model);
      Navigator n;
      n.model = *rulebase.model;
      n.evaluator = fuzzy::make_evaluator("native", n.model);
      const sim::NavigatorBindingResult bound = sim::bind_navigator(n.model);
      REQUIRE(bound.binding);
      n.binding = *bound.binding;
      navigators.emplace(base.scenario.rulebase, std::move(n));
    }
    bases.push_back(std::move(base));
  }
  REQUIRE(bases.size() >= 5);

  std::mt19937_64 random(seed);
  std::map<std::string, int> end_reasons;
  double deepest = 0.0, fastest = 0.0, fastest_turn = 0.0, fastest_wheel = 0.0;
  long collisions = 0, undefined_navigation = 0;
  for (long w = 0; w < worlds; ++w) {
    const Base& base = bases[static_cast<std::size_t>(w) % bases.size()];
    std::string description;
    const sim::Scenario scenario = vary(base.scenario, base.vehicle, random, static_cast<int>(w), description);
    const sim::World world(scenario);
    const Navigator& navigator = navigators.at(scenario.rulebase);
    sim::RunSetup setup;
    setup.scenario = &scenario;
    setup.world = &world;
    setup.vehicle = &base.vehicle;
    setup.navigator = navigator.evaluator.get();
    setup.binding = navigator.binding;
    const sim::RunResult result = sim::run(setup);
    const sim::Metrics& m = result.metrics;
    INFO("world " << w << ": " << base.name << ", " << description << " -> " << sim::name_of(m.end_reason)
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
    const double penetration_bound = 0.5 * base.vehicle.penetration_tolerance + 4.5 * dt;
    CHECK(m.max_penetration_m <= penetration_bound);

    // Bounded speeds. The navigator asks for at most 3 m/s (the `speed` output's range) and
    // +-2 rad/s (`yawrate`); the bounds allow the controllers' overshoot and a downhill slope:
    // 3.5 m/s, 2.5 rad/s. A wheel at 3.5 m/s turns at 70 rad/s (r_t = 0.05 m); spinning on a
    // slippery floor may turn it faster, up to the servo's command: 150 rad/s bounds that.
    CHECK(m.max_speed_mps <= 3.5);
    for (const sim::TraceRow& row : result.trace) {
      CHECK(std::isfinite(row.x));
      CHECK(std::isfinite(row.y));
      CHECK(std::abs(row.speed) <= 3.5);
      CHECK(std::abs(row.yaw_rate) <= 2.5);
      CHECK(std::abs(row.omega_right) <= 150.0);
      CHECK(std::abs(row.omega_left) <= 150.0);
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
  summary << worlds << " worlds (seed " << seed << "):";
  for (const auto& [reason, n] : end_reasons) summary << " " << reason << " " << n;
  summary << "; deepest penetration " << deepest * 1e3 << " mm, fastest " << fastest << " m/s, "
          << fastest_turn << " rad/s, wheels " << fastest_wheel << " rad/s; " << collisions << " collisions, "
          << undefined_navigation << " navigation periods with an undefined output";
  WARN(summary.str());  // shown in the test log: the figures of docs/reliability.md
}
