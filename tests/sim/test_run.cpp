// SPDX-License-Identifier: GPL-3.0-or-later
// The closed loop (sim/run.hpp): impacts, determinism, divergence, metrics against hand-computed
// values, ground zones, end conditions, and the pieces that connect the modules.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <thread>

#include "run_fixture.hpp"
#include "sim/run.hpp"
#include "sim/run_output.hpp"

using namespace fuzzynav;
using namespace fuzzynav::sim;
using fuzzynav::test::load_run;
using fuzzynav::test::shipped_scenario;
using fuzzynav::test::sim_data;

namespace {

// The metrics as (name, JSON-ish text) without the clock-dependent ones.
std::vector<std::pair<std::string, std::string>> deterministic_metrics(const Metrics& m) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const MetricField& f : metric_fields(m)) {
    if (is_wall_clock_metric(f.name)) continue;
    std::string text = std::visit(
        [](const auto& v) -> std::string {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::nullptr_t>)
            return "null";
          else if constexpr (std::is_same_v<T, std::string>)
            return v;
          else {
            char buffer[40];
            std::snprintf(buffer, sizeof buffer, "%.17g", static_cast<double>(v));
            return buffer;
          }
        },
        f.value);
    out.emplace_back(f.name, text);
  }
  return out;
}

bool all_finite(const TraceRow& r) {
  const double values[] = {r.t,
                           r.x,
                           r.y,
                           r.yaw,
                           r.speed,
                           r.lateral_speed,
                           r.yaw_rate,
                           r.omega_right,
                           r.omega_left,
                           r.slip_right,
                           r.slip_left,
                           r.fx_right,
                           r.fx_left,
                           r.fy_right,
                           r.fy_left,
                           r.fz_right,
                           r.fz_left,
                           r.speed_ref,
                           r.yaw_rate_ref,
                           r.mu,
                           r.mu_estimate,
                           r.clearance};
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

TEST_CASE("a robot driven straight at a wall registers the impact and does not pass through",
          "[run][impact]") {
  for (const ControllerKind controller : {ControllerKind::Kinematic, ControllerKind::Dynamic}) {
    auto loaded = load_run(sim_data("wall_ahead.json"));
    loaded.scenario.controller = controller;
    INFO("controller " << name_of(controller));
    const RunResult result = run(loaded.setup());
    const Metrics& m = result.metrics;
    const double wall_x = 3.0, front = loaded.vehicle.footprint.front;
    // The physics step moves the robot at most v dt (1 m/s x 1 ms, with 10 % for the speed
    // overshoot) into the wall before the impact response; it then keeps at most half the
    // vehicle's penetration tolerance.
    const double worst_step_penetration = 1.1 * 1.0 * loaded.scenario.timing.physics_step;
    CHECK(m.collisions >= 1);
    CHECK(m.min_clearance_m == 0.0);
    CHECK(m.max_penetration_m > 0.0);
    CHECK(m.max_penetration_m <= worst_step_penetration + 0.5 * loaded.vehicle.penetration_tolerance);
    REQUIRE_FALSE(result.collision_events.empty());
    CHECK(result.collision_events.front().point.x == Approx(wall_x).margin(worst_step_penetration));
    // Front edge (heading stays 0: the impact is head-on) never beyond the wall by more than the
    // half tolerance the correction leaves, sampled at every trace row.
    double furthest = -1e9;
    int rows_in_contact = 0;
    for (const TraceRow& row : result.trace) {
      furthest = std::max(furthest, row.x + front * std::cos(row.yaw));
      rows_in_contact += row.contacts > 0 ? 1 : 0;
    }
    CHECK(furthest <= wall_x + 0.5 * loaded.vehicle.penetration_tolerance + 1e-9);
    CHECK(rows_in_contact > 10);  // pushed against the wall, not bounced off it for good
    // At the end it rests against the wall (within 2 cm: the restitution bounce has died out).
    const TraceRow& last = result.trace.back();
    CHECK(last.x + front >= wall_x - 0.02);
    CHECK(std::abs(last.speed) < 0.05);
    CHECK(m.end_reason == EndReason::TimeLimit);  // stuck detection is off in this scenario
    CHECK(m.sim_time_s == Approx(6.0).margin(1e-9));
  }
}

TEST_CASE("the same scenario and seeds give a byte-identical trace and metrics, on any thread",
          "[run][determinism]") {
  auto loaded = load_run(shipped_scenario("paper_s_bend_low_mu.json"));
  loaded.scenario.sensors.noise_sigma = 0.02;  // exercise both noise streams
  loaded.scenario.localisation.position_sigma = 0.01;
  loaded.scenario.localisation.heading_sigma = 0.01;
  loaded.scenario.localisation.speed_sigma = 0.02;
  const RunResult first = run(loaded.setup());
  const RunResult second = run(loaded.setup());
  RunResult on_threads[2];
  {
    std::thread a([&] { on_threads[0] = run(loaded.setup()); });
    std::thread b([&] { on_threads[1] = run(loaded.setup()); });
    a.join();
    b.join();
  }
  const std::string trace = trace_csv(first);
  CHECK(trace.size() > 10000);
  CHECK(trace == trace_csv(second));
  CHECK(trace == trace_csv(on_threads[0]));
  CHECK(trace == trace_csv(on_threads[1]));
  const auto metrics = deterministic_metrics(first.metrics);
  CHECK(metrics == deterministic_metrics(second.metrics));
  CHECK(metrics == deterministic_metrics(on_threads[1].metrics));

  // Another seed gives another run (the check above can fail).
  loaded.scenario.sensors.seed = 99;
  CHECK(trace_csv(run(loaded.setup())) != trace);
}

TEST_CASE("a run with a non-finite parameter ends as diverged and emits no NaN", "[run][divergence]") {
  auto loaded = load_run(sim_data("corridor_offset.json"));
  loaded.vehicle.mass = std::numeric_limits<double>::quiet_NaN();
  const RunResult result = run(loaded.setup());
  const Metrics& m = result.metrics;
  CHECK(m.end_reason == EndReason::Diverged);
  CHECK_FALSE(m.reached_goal);
  CHECK(m.diverged_time_s == 0.0);
  CHECK_FALSE(m.diverged_variable.empty());
  for (const TraceRow& row : result.trace) CHECK(all_finite(row));
  const std::string csv = trace_csv(result), json = metrics_json(m);
  CHECK(csv.find("nan") == std::string::npos);
  CHECK(json.find("nan") == std::string::npos);
  CHECK(json.find("\"end_reason\": \"diverged\"") != std::string::npos);
}

TEST_CASE("a floor that turns non-finite mid-run ends the run there, naming the ground",
          "[run][divergence]") {
  auto loaded = load_run(sim_data("corridor_offset.json"));
  GroundZone broken;
  broken.name = "broken";
  broken.polygon = {{4, -1}, {6, -1}, {6, 1}, {4, 1}};
  broken.mu = std::numeric_limits<double>::quiet_NaN();  // the file reader refuses this; the API does not
  loaded.scenario.zones.push_back(broken);
  loaded.rebuild_world();
  const RunResult result = run(loaded.setup());
  const Metrics& m = result.metrics;
  CHECK(m.end_reason == EndReason::Diverged);
  CHECK(m.diverged_variable == "ground");
  // The reference point reaches x = 4 after about 4 s at 1 m/s (plus the start from rest).
  CHECK(m.diverged_time_s > 3.5);
  CHECK(m.diverged_time_s < 6.0);
  REQUIRE_FALSE(result.trace.empty());
  CHECK(result.trace.back().x < 4.0 + 0.06);  // last row: within one navigation period of the zone
  for (const TraceRow& row : result.trace) CHECK(all_finite(row));
}

TEST_CASE("centre deviation, path length and speed in a corridor, against hand-computed values",
          "[run][metrics]") {
  auto loaded = load_run(sim_data("corridor_offset.json"));
  const RunResult result = run(loaded.setup());
  const Metrics& m = result.metrics;
  REQUIRE(m.reached_goal);
  // Walls at y = +-1, robot 0.3 m left of the middle, driving straight: the left and right
  // clearances are 1 - 0.3 - w and 1 + 0.3 - w (w the half-width), half their difference is
  // -0.3 m at every sample. 5 mm: the lateral drift of a 2WD robot on casters over 9 m.
  CHECK(m.rms_center_deviation_m == Approx(0.3).margin(0.005));
  CHECK(m.center_deviation_samples > 100);
  // Straight line from x = 0 to the goal disc around (9, 0.3): 9 m minus the goal radius.
  CHECK(m.path_length_m == Approx(9.0 - loaded.scenario.goal_radius).margin(0.01));
  CHECK(m.max_speed_mps == Approx(1.0).margin(0.05));  // the navigator asks for 1 m/s
  CHECK(m.trip_time_s > 8.7);                          // 8.7 m at no more than 1 m/s
  CHECK(m.collisions == 0);
  CHECK(m.min_clearance_m == Approx(1.0 - 0.3 - loaded.vehicle.footprint.half_width).margin(0.005));
  // The motors deliver at least the work against rolling resistance over the path
  // (f_r m g x path, the dominant loss at 1 m/s), and not ten times more.
  const double rolling = loaded.vehicle.rolling_resistance * loaded.vehicle.mass * loaded.vehicle.gravity;
  CHECK(m.energy_j > rolling * m.path_length_m);
  CHECK(m.energy_j < 10.0 * rolling * m.path_length_m);
  // One trace row per navigation period from t = 0, plus the final state.
  const double period = loaded.scenario.timing.navigation_period;
  CHECK(result.trace_period_s == Approx(period));
  CHECK(result.trace.size() == static_cast<std::size_t>(std::floor(m.sim_time_s / period + 1e-9)) + 2);
  CHECK(result.trace.back().t == Approx(m.sim_time_s));
}

TEST_CASE("the floor under the robot follows the ground zones", "[run][ground]") {
  auto loaded = load_run(shipped_scenario("friction_patch.json"));
  const RunResult result = run(loaded.setup());
  REQUIRE(result.metrics.reached_goal);
  int in_patch = 0, outside = 0;
  for (const TraceRow& row : result.trace) {
    if (row.x > 8.05 && row.x < 13.95) {
      CHECK(row.mu == 0.3);
      ++in_patch;
    } else if (row.x < 7.95 || row.x > 14.05) {
      CHECK(row.mu == 0.75);
      ++outside;
    }
  }
  CHECK(in_patch > 50);
  CHECK(outside > 50);
}

TEST_CASE("the paper's navigator stops in front of a post on the line to its target (a Table 1 dead end)",
          "[run][stuck]") {
  auto loaded = load_run(sim_data("dead_end_on_target_line.json"));
  const RunResult result = run(loaded.setup());
  const Metrics& m = result.metrics;
  CHECK(m.end_reason == EndReason::Stuck);
  CHECK(m.collisions == 0);
  // Stopped short of the post (centre x = 5, radius 0.3) with its front edge.
  CHECK(result.trace.back().x + loaded.vehicle.footprint.front < 5.0 - 0.3);
  // Stuck: the window (10 s) passed with less than 0.1 m of motion.
  CHECK(m.sim_time_s > loaded.scenario.stuck.window);
  CHECK(m.sim_time_s < loaded.scenario.timing.time_limit);
}

TEST_CASE("metrics.json carries the issue's metric names", "[run][output]") {
  auto loaded = load_run(sim_data("corridor_offset.json"));
  loaded.scenario.timing.time_limit = 1.0;
  const RunResult result = run(loaded.setup());
  const std::string json = metrics_json(result.metrics);
  for (const char* name : {"reached_goal", "end_reason", "trip_time_s", "path_length_m", "collisions",
                           "min_clearance_m", "rms_center_deviation_m", "rms_jerk", "rms_yaw_accel",
                           "max_slip_ratio", "energy_j", "sim_time_s", "wall_time_s", "real_time_factor"})
    CHECK(json.find("\"" + std::string(name) + "\":") != std::string::npos);
  CHECK(json.find("\"end_reason\": \"time_limit\"") != std::string::npos);
  CHECK(json.find("\"trip_time_s\": null") != std::string::npos);  // not reached: no trip time
  const std::string csv = trace_csv(result);
  const std::string header = csv.substr(0, csv.find('\n'));
  for (const char* column : {"t,x,y,yaw,speed", "omega_right", "slip_right", "fx_right", "fy_left", "course",
                             "proximityFwd", "proximityLft", "motion", "speed_ref", "yaw_rate_ref"})
    CHECK(header.find(column) != std::string::npos);
}

TEST_CASE("a run refuses a setup it cannot run", "[run][setup]") {
  auto loaded = load_run(sim_data("corridor_offset.json"));
  RunSetup setup = loaded.setup();
  setup.navigator = nullptr;
  CHECK_THROWS_AS(Simulation(setup), std::invalid_argument);
  loaded.scenario.timing.navigation_period = 0.0505;  // not a multiple of 1 ms
  CHECK_THROWS_AS(Simulation(loaded.setup()), std::invalid_argument);
}

TEST_CASE("a run's trace holds the rulebase's inputs by name, finite, in every row", "[run][trace]") {
  auto loaded = load_run(shipped_scenario("friction_patch.json"));
  const RunResult result = run(loaded.setup());
  REQUIRE(result.input_names.size() == loaded.model.inputs.size());
  for (std::size_t i = 0; i < result.input_names.size(); ++i)
    CHECK(result.input_names[i] == loaded.model.inputs[i].name);
  REQUIRE(result.trace_inputs.size() == result.trace.size() * result.input_names.size());
  for (double v : result.trace_inputs) CHECK(std::isfinite(v));
  // Without a planner the goal is the target, and the navigator always tracks it.
  for (const TraceRow& row : result.trace) {
    CHECK(row.goal_x == loaded.scenario.target.x);
    CHECK(row.goal_y == loaded.scenario.target.y);
    CHECK(row.nav_state == nav::NavMode::Track);
  }
}

TEST_CASE("the world's footprint and slopes follow the vehicle model's conventions", "[run][conventions]") {
  vehicle::Params params;
  params.footprint = {0.3, 0.25, 0.2};
  const Footprint f = footprint_of(params);
  CHECK(f.front == 0.3);
  CHECK(f.rear == 0.25);
  CHECK(f.half_width == 0.2);

  // docs/model.md: sin(gamma_x) = sin(gX) cos(yaw) + sin(gY) sin(yaw), sin(gamma_y) =
  // -sin(gX) sin(yaw) + sin(gY) cos(yaw), with the floor's inclinations gX, gY along world X, Y.
  Ground ground;
  ground.slope = 0.2;
  for (double direction : {0.0, 0.7, 2.0, -2.5}) {
    ground.slope_direction = direction;
    const vehicle::Ground v = vehicle_ground(ground);
    CHECK(v.mu == ground.mu);
    CHECK(v.rolling_resistance == ground.rolling_resistance);
    for (double yaw : {0.0, 0.4, 1.9, -1.2, 3.0}) {
      const BodySlope body = slope_in_body_frame(ground, yaw);
      const double sin_x = std::sin(v.slope_x) * std::cos(yaw) + std::sin(v.slope_y) * std::sin(yaw);
      const double sin_y = -std::sin(v.slope_x) * std::sin(yaw) + std::sin(v.slope_y) * std::cos(yaw);
      CHECK(std::sin(body.pitch) == Approx(sin_x).margin(1e-12));
      CHECK(std::sin(body.roll) == Approx(sin_y).margin(1e-12));
    }
  }
  // Uphill towards +x: the vehicle's floor rises along +X.
  ground.slope_direction = 0.0;
  CHECK(vehicle_ground(ground).slope_x == Approx(0.2).margin(1e-12));
  CHECK(vehicle_ground(ground).slope_y == Approx(0.0).margin(1e-12));
}

TEST_CASE("the mu override sets the floor and scales the zones' friction", "[run][mu]") {
  Scenario s;
  s.ground.mu = 0.75;
  GroundZone wet;
  wet.polygon = {{0, 0}, {1, 0}, {1, 1}};
  wet.mu = 0.3;
  GroundZone ramp;
  ramp.polygon = {{0, 0}, {1, 0}, {1, 1}};
  ramp.slope = 0.1;  // no mu of its own: the floor's
  GroundZone grippy;
  grippy.polygon = {{0, 0}, {1, 0}, {1, 1}};
  grippy.mu = 1.9;
  s.zones = {wet, ramp, grippy};
  apply_mu_override(s, 0.45);
  CHECK(s.ground.mu == 0.45);
  CHECK(*s.zones[0].mu == Approx(0.3 * 0.45 / 0.75));
  CHECK_FALSE(s.zones[1].mu);
  CHECK(s.zones[1].ground(s.ground).mu == 0.45);
  CHECK(*s.zones[2].mu == Approx(1.9 * 0.6));
  apply_mu_override(s, 1.5);
  CHECK(*s.zones[2].mu == 2.0);  // capped at the format's limit
}

TEST_CASE("the paper labyrinth names its sectors for the centre-deviation figures", "[run][regions]") {
  const ScenarioLoad load = load_scenario(shipped_scenario("paper_labyrinth.json"));
  REQUIRE(load.scenario);
  const std::vector<Region> regions = regions_from_metadata(*load.scenario);
  REQUIRE(regions.size() == 3);
  CHECK(regions[0].name == "A");
  CHECK(regions[1].name == "B");
  CHECK(regions[2].name == "C");
  CHECK(regions[0].box.min.x == 0.0);
  CHECK(regions[0].box.max.x == 14.5);
  Scenario none;
  CHECK(regions_from_metadata(none).empty());
  none.metadata = R"({"sectors": {"A": {"from": [0, 0]}}})";  // no "to": malformed, ignored
  CHECK(regions_from_metadata(none).empty());
}

TEST_CASE("a long time limit traces every n-th navigation period, within kMaxTraceRows", "[run][output]") {
  auto loaded = load_run(sim_data("corridor_offset.json"));
  // 6000 s at 50 ms are 120 000 periods: more than kMaxTraceRows, so every second one.
  loaded.scenario.timing.time_limit = 6000.0;
  const RunResult result = run(loaded.setup());
  REQUIRE(result.metrics.reached_goal);  // after about 9 s
  CHECK(result.trace_period_s == Approx(0.1));
  CHECK(result.trace[1].t == Approx(0.1));
  CHECK(result.trace.size() ==
        static_cast<std::size_t>(std::floor(result.metrics.sim_time_s / 0.1 + 1e-9)) + 2);
  CHECK(result.trace.capacity() <= kMaxTraceRows + 3);
}
