// SPDX-License-Identifier: GPL-3.0-or-later
// The closed loop of the paper (Sec. 3-5): range sensors -> navigator adapter -> fuzzy
// navigator -> controller -> vehicle, in a world with walls, obstacles and ground zones; the
// run's metrics and its trace. docs/scenario-format.md ("Runs") describes what a run does and
// how each metric is defined.
//
// Threads: everything a run reads is shared and const (Scenario, World, vehicle::Params, the
// compiled navigator nav::Navigator and its rulebase's prototype Evaluator); a Simulation owns
// everything it changes (vehicle state, controller, the nav::NavigatorState with its clone of
// the evaluator, its map and planner, sensors' caches, noise generators, traces). Any number of
// Simulations may run at once on different threads over the same shared objects.
//
// The step loop (Simulation::run) allocates nothing and throws nothing of its own: traces and
// buffers are sized by the constructor from the time limit, and numeric faults end the run as
// "diverged" (with the time and the variable) instead of propagating a NaN. With the native
// fuzzy engine the whole run throws nothing; the fuzzylite backend allocates inside its own
// evaluation and whatever it throws (std::bad_alloc, fl::Exception) leaves run().
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "control/controller.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "fuzzy_engine/model.hpp"
#include "nav/navigator.hpp"
#include "nav/state.hpp"
#include "sim/geometry.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"
#include "vehicle/model.hpp"

namespace fuzzynav::sim {

// ---------------------------------------------------------------------------------------------
// Connecting the parts

// The footprint the world tests for contacts: the vehicle's outline (vehicle::Params::footprint,
// same body-frame convention: extents from the mass centre, x forward, y left).
Footprint footprint_of(const vehicle::Params& params);

// The scenario's ground as the vehicle model takes it: the floor plane's inclinations along
// world X and Y, sin(slope_x) = sin(slope) cos(slope_direction), sin(slope_y) = sin(slope)
// sin(slope_direction) (the vehicle rotates them into its body frame with the yaw).
vehicle::Ground vehicle_ground(const Ground& ground);

// `--mu M`: the floor outside the zones gets mu = M, and every zone's mu is scaled by the same
// factor M / (the scenario's mu), so a patch keeps its friction relative to the floor (a zone
// without its own mu simply has M). Scaled values are capped at 2, the format's limit.
void apply_mu_override(Scenario& scenario, double mu);

// A named box of the world over which the centre deviation is also reported (the paper's
// sectors A, B, C). Boxes may touch; a point on a shared edge counts for both.
struct Region {
  std::string name;
  Bounds box;
};
// The regions a scenario names in `metadata.sectors` ({"A": {"from": [x, y], "to": [x, y]},
// ...}, in file order); empty when there are none or they are malformed.
std::vector<Region> regions_from_metadata(const Scenario& scenario);

// ---------------------------------------------------------------------------------------------
// Numeric faults (a run's "diverged" end; `fuzzynav drive` names them the same way)

// Which variable made a vehicle step non-finite: "input.omega_right", "input.omega_left",
// "ground", else the first state variable ("x", "y", "yaw", "u", "v", "r", "omega_right",
// "omega_left", "caster_front", "caster_rear") whose value, derivative, or value after one of
// RK4's stages (or Euler's step) is not finite; "state" when the step itself overflowed.
const char* non_finite_variable(const vehicle::Params& params, const vehicle::State& state,
                                const vehicle::Input& input, const vehicle::Ground& ground, double dt);
// The same for a non-finite vehicle::evaluate() at a finite state: "tire forces" instead of "state".
const char* non_finite_outputs_variable(const vehicle::Params& params, const vehicle::State& state,
                                        const vehicle::Input& input, const vehicle::Ground& ground,
                                        double dt);
// Whether the model's forces and accelerations at a state are all finite (what traces read).
bool outputs_finite(const vehicle::Outputs& outputs);

// ---------------------------------------------------------------------------------------------
// Results

// Unreachable: the navigator's planner found no path to the target in its map for its
// `unreachable_after`. Stopped: RunOptions::stop_at ended the run (fuzzynav explain).
enum class EndReason { GoalReached, TimeLimit, Stuck, Diverged, Unreachable, Stopped };
// "goal_reached", "time_limit", "stuck", "diverged", "unreachable", "stopped"
std::string_view name_of(EndReason reason);

struct RegionDeviation {
  std::string name;
  double rms_center_deviation_m = std::numeric_limits<double>::quiet_NaN();  // NaN: no sample
  long samples = 0;  // navigation periods in the region with both side walls in range
};

// The metrics of one run (metrics.json). docs/scenario-format.md, "Metrics", defines each one.
struct Metrics {
  bool reached_goal = false;
  EndReason end_reason = EndReason::TimeLimit;
  double trip_time_s = std::numeric_limits<double>::quiet_NaN();  // NaN (null) unless reached
  double path_length_m = 0.0;
  long collisions = 0;
  double min_clearance_m = 0.0;
  double rms_center_deviation_m = std::numeric_limits<double>::quiet_NaN();
  double rms_jerk = 0.0;       // m/s^3, longitudinal
  double rms_yaw_accel = 0.0;  // rad/s^2
  double max_slip_ratio = 0.0;
  double energy_j = 0.0;  // work the motors deliver (positive part)
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;       // wall clock of the step loop (not deterministic)
  double real_time_factor = 0.0;  // sim_time_s / wall_time_s (not deterministic)
  double cpu_time_s = 0.0;        // CPU time of the step loop's thread (not deterministic)

  // Beyond the list.
  double final_distance_to_target_m = 0.0;
  double mean_speed_mps = 0.0;     // path_length_m / sim_time_s
  double max_speed_mps = 0.0;      // largest |forward speed|
  double max_penetration_m = 0.0;  // deepest overlap with the world found before the impact response
  long center_deviation_samples = 0;
  std::vector<RegionDeviation> regions;
  long controller_faults = 0;    // control::Controller::numeric_faults()
  long navigator_undefined = 0;  // navigation periods with a non-finite navigator output (taken as 0)
  // The navigation layers (nav/state.hpp; 0 without them).
  long replans = 0;             // plans made or repaired because the map changed
  double planning_cpu_s = 0.0;  // CPU time of the planner (not deterministic)
  double mapping_cpu_s = 0.0;   // CPU time of the map updates (not deterministic)
  long recoveries = 0;          // recovery attempts
  long map_cells_known = 0;     // map cells observed at least once
  double diverged_time_s = std::numeric_limits<double>::quiet_NaN();
  std::string diverged_variable;  // e.g. "u" or "input.omega_right"; empty unless diverged
  std::string navigator;          // the navigator's name
  std::string controller;         // "kinematic" / "dynamic"
  std::string engine;             // the evaluator's backend
  std::string integrator;         // "rk4" / "semi-implicit-euler"
};

// One row of trace.csv: the state at the start of a navigation period and what the loop did
// with it.
struct TraceRow {
  double t = 0.0;
  double x = 0.0, y = 0.0, yaw = 0.0;                       // mass centre, heading (continuous)
  double speed = 0.0, lateral_speed = 0.0, yaw_rate = 0.0;  // u, v, r
  double omega_right = 0.0, omega_left = 0.0;               // wheel speeds, rad/s
  double omega_cmd_right = 0.0, omega_cmd_left = 0.0;       // the controller's wheel commands
  double slip_right = 0.0, slip_left = 0.0;                 // slip ratios
  double slip_angle_right = 0.0, slip_angle_left = 0.0;     // rad
  double fx_right = 0.0, fx_left = 0.0, fy_right = 0.0, fy_left = 0.0, fz_right = 0.0, fz_left = 0.0;
  // The rulebase's inputs are in RunResult::trace_inputs (this row's block).
  double speed_ref = 0.0, yaw_rate_ref = 0.0;  // the navigator's commands
  double mu = 0.0;                             // floor under the robot
  double mu_estimate = 0.0;                    // the controller's
  double clearance = 0.0;                      // to the nearest wall or obstacle (capped at the sensor range)
  int contacts = 0;                            // contact points in the last physics step
  double goal_x = 0.0, goal_y = 0.0;           // the goal the rulebase steered for (the sub-goal)
  nav::NavMode nav_state = nav::NavMode::Track;
};

struct CollisionEvent {
  double time = 0.0;
  Vec2 point;
  std::uint32_t body = 0;  // World numbering: walls first, then obstacles
};

struct RunResult {
  Metrics metrics;
  std::vector<TraceRow> trace;                   // one row per trace period, plus the final state
  std::vector<std::string> input_names;          // the rulebase's inputs, in model order
  std::vector<double> trace_inputs;              // per trace row, the rulebase's inputs (row-major)
  std::vector<CollisionEvent> collision_events;  // the first kMaxCollisionEvents collisions
  double trace_period_s = 0.0;
  // The navigator's map and last path at the end (runs with a trace and a navigator that maps:
  // DIR/map.json, the reports' layers).
  std::optional<nav::MapSnapshot> map;
};

inline constexpr std::size_t kMaxCollisionEvents = 1000;
inline constexpr std::size_t kMaxTraceRows = 100'000;  // about 30 MB; longer runs trace every n-th period

// ---------------------------------------------------------------------------------------------
// Running

// What a run shares with other runs: all const, all must outlive the Simulation. The scenario
// says the controller, the timing, the sensors, the noise and the end conditions; `world` must
// have been built from it (after any --mu override). The scenario's physics step and
// integrator (timing.integrator; "vehicle": the vehicle file's) are used.
struct RunSetup {
  const Scenario* scenario = nullptr;
  const World* world = nullptr;
  const vehicle::Params* vehicle = nullptr;
  const fuzzy::Evaluator* navigator = nullptr;  // the rulebase's evaluator, a prototype: the run clones it
  const nav::Navigator* navigation = nullptr;   // the compiled navigator (features, outputs, layers)
};

struct RunOptions {
  bool record_trace = true;
  std::vector<Region> regions;  // extra centre-deviation figures (Metrics::regions)
  // The controller's options; absent: the defaults with initial_mu = the vehicle's nominal mu.
  std::optional<control::ControllerOptions> controller;
  // The run stops (EndReason::Stopped) before the first navigation step after this time.
  double stop_at = std::numeric_limits<double>::infinity();
};

class Simulation {
 public:
  // Prepares a run: clones the navigator, builds the controller, sensors and buffers. Throws
  // std::invalid_argument for a setup that cannot run (missing part, evaluator with the wrong
  // number of variables, navigation period not a multiple of the physics step).
  explicit Simulation(const RunSetup& setup, RunOptions options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Runs from the start pose to the end (once; later calls return the same result).
  // Allocates nothing; throws only what the navigator's evaluator throws (the native engine:
  // nothing; see the top of this file).
  const RunResult& run();
  // run(), then the result moved out (the Simulation keeps an empty one).
  RunResult take_result();
  // The navigator as the run left it (its map, its last path, the last step's features).
  const nav::NavigatorState& navigator_state() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Simulation(setup, options).run(), returned by value.
RunResult run(const RunSetup& setup, const RunOptions& options = {});

}  // namespace fuzzynav::sim
