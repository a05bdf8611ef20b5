// SPDX-License-Identifier: GPL-3.0-or-later
// A navigator at work: the per-run, mutable part (MuJoCo's model/data split: nav::Navigator is
// the const model every run shares, NavigatorState the data one run owns).
//
// Every navigation period the closed loop (sim/run.cpp) hands the state an Observation: the pose
// and speeds as localisation reports them, the readings of the sectors the navigator declared
// and, when one arrived, a scan. step() then runs the layers (map update, planner, recovery),
// computes every feature, evaluates the rulebase and returns the speed and yaw-rate command.
// It allocates nothing and is deterministic: the same observations give the same commands.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "fuzzy_engine/evaluator.hpp"
#include "nav/geometry.hpp"
#include "nav/navigator.hpp"

namespace fuzzynav::nav {

// One ray of a sector or of the scanner, in the body frame: `range` is the distance from the
// reference point to the hit, or the sensor's range when `hit` is false.
struct RayReading {
  double angle = 0.0;  // rad, body frame
  double range = 0.0;  // m
  bool hit = false;
};

struct Observation {
  double time = 0.0;  // s since the start
  Pose pose;          // as localisation reports it
  double forward_speed = 0.0;
  double lateral_speed = 0.0;
  double yaw_rate = 0.0;
  std::span<const double> sectors;          // one reading per sector (NavigatorState::sectors())
  std::span<const RayReading> sector_rays;  // the sectors' rays, when the map reads them
  std::span<const RayReading> scan;         // the scanner's rays, on a step a scan arrived
};

struct Command {
  double speed = 0.0;     // m/s
  double yaw_rate = 0.0;  // rad/s
};

// What the navigator is doing (trace.csv `nav_state`, docs/navigation.md).
enum class NavMode {
  Track,        // the rulebase steers for the goal (always, without layers)
  Backoff,      // recovery: reversing
  Replan,       // recovery: one step planning afresh from where the backoff ended
  Turn,         // recovery: turning on the spot towards the path
  NoPath,       // the planner finds no path in the known map: turning on the spot, looking
  Unreachable,  // no path for `unreachable_after`: the run ends
};
std::string_view name_of(NavMode mode);

// What a run tells its navigator once, at the start.
struct RunContext {
  Pose start;
  Point target;
  double goal_radius = 0.3;
  Footprint footprint;
  SectorGeometry sensor_defaults;  // the scenario's `sensors`: what a sector leaves out
  double navigation_period = 0.05;
};

struct NavigatorStats {
  long replans = 0;             // plans made or repaired because the map changed
  long expansions = 0;          // cells the planner expanded, over all its searches
  long recoveries = 0;          // recovery attempts started
  double planning_cpu_s = 0.0;  // CPU time in the planner (not deterministic)
  double mapping_cpu_s = 0.0;   // CPU time updating the map (not deterministic)
  long map_cells_known = 0;     // cells a ray observed at least once
};

class OccupancyGrid;
class Planner;

class NavigatorState {
 public:
  // `evaluator` evaluates the navigator's rulebase (one per run; the state owns it). Throws
  // std::invalid_argument for a setup that cannot run (an evaluator with other variables, a
  // sector or a map that cannot be built).
  NavigatorState(const Navigator& navigator, std::unique_ptr<fuzzy::Evaluator> evaluator,
                 const RunContext& context);
  ~NavigatorState();
  NavigatorState(const NavigatorState&) = delete;
  NavigatorState& operator=(const NavigatorState&) = delete;

  const Navigator& navigator() const { return *navigator_; }
  fuzzy::Evaluator& evaluator() { return *evaluator_; }
  // The sectors to read every step, with the scenario's values filled in, in feature order.
  std::span<const SectorGeometry> sectors() const { return sectors_; }
  // Whether the map reads the sectors' rays (Observation::sector_rays).
  bool wants_sector_rays() const;
  // The scanner, when there is one, and whether a scan is due at `time`.
  const ScannerSpec* scanner() const;
  bool scan_due(double time) const;

  // One navigation step. Not noexcept: the evaluator's backend may throw (fuzzylite).
  Command step(const Observation& observation);

  // The last step.
  std::span<const double> features() const { return features_; }  // raw values, feature order
  std::span<const double> inputs() const { return inputs_; }      // rulebase inputs, model order
  std::span<const double> outputs() const { return outputs_; }    // rulebase outputs, model order
  Command command() const { return command_; }
  bool undefined() const { return undefined_; }  // a command output was not finite (taken as 0)
  NavMode mode() const { return mode_; }
  Point goal() const { return goal_; }  // the sub-goal (the target without a planner)
  double time() const { return time_; }
  // The pose and speeds the last step was given (localisation's, as the features saw them).
  Pose pose() const { return pose_; }
  double forward_speed() const { return forward_speed_; }
  double yaw_rate() const { return yaw_rate_; }
  bool unreachable() const { return mode_ == NavMode::Unreachable; }

  NavigatorStats stats() const;
  const OccupancyGrid* map() const { return map_.get(); }
  const Planner* planner() const { return planner_.get(); }
  // The last planned path, robot to goal (empty without a planner). Allocates: for reports.
  std::vector<Point> path() const;

 private:
  void update_layers(const Observation& observation);
  void choose_goal(const Observation& observation);
  void recover(const Observation& observation);
  void measure_gaps(const Observation& observation);
  // The free distance ahead of the front edge and behind the rear edge, within the footprint's
  // width, from the latest rays (the scan's less the distance driven since it).
  double front_gap(Point here) const;
  double rear_gap(Point here) const;

  const Navigator* navigator_;
  std::unique_ptr<fuzzy::Evaluator> evaluator_;
  RunContext context_;
  std::vector<SectorGeometry> sectors_;
  std::vector<double> features_;
  std::vector<double> inputs_;
  std::vector<double> outputs_;
  std::vector<double> previous_outputs_;
  Command command_;
  bool undefined_ = false;
  NavMode mode_ = NavMode::Track;
  Point goal_;
  double time_ = 0.0;
  Pose pose_;
  double forward_speed_ = 0.0;
  double yaw_rate_ = 0.0;
  double next_scan_ = 0.0;
  double no_path_since_ = -1.0;
  double next_plan_ = 0.0;  // when the planner last lost its path (-1: it has one)
  struct Gaps {
    double front = 1e300;
    double rear = 1e300;
  };
  Gaps sector_gaps_;  // this step's sector rays
  Gaps scan_gaps_;    // the last scan's
  Point scan_at_;     // where the last scan was taken

  std::unique_ptr<OccupancyGrid> map_;
  std::unique_ptr<Planner> planner_;
  struct Recovery;
  std::unique_ptr<Recovery> recovery_;
  NavigatorStats stats_;
};

}  // namespace fuzzynav::nav
