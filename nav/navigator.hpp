// SPDX-License-Identifier: GPL-3.0-or-later
// Navigator files: the navigator as data (docs/navigation.md, schema docs/navigator.schema.json).
//
// A navigator says what the robot senses (range sectors, an optional scanning range finder), how
// each input of its rulebase is computed (a feature of the catalogue below, with parameters),
// which rulebase outputs are the speed and yaw-rate commands, and which layers run above the
// rulebase (an occupancy map, a global planner, a recovery state machine).
//
//   nav::NavigatorLoad load = nav::load_navigator("scenarios/navigators/planned.json");
//   // or nav::parse_navigator(text, "planned.json", base_directory) for an edited document
//   nav::NavigatorBind bound = nav::bind_navigator(*load.spec, rulebase_model, "rodic_mester.fll");
//   // bound.navigator: the compiled, const navigator every run shares (nav/state.hpp runs it)
//
// Every error names the file, line, column and JSON path, like the scenario and suite readers;
// errors found when the navigator meets its rulebase (an input without a feature, a feature for
// an input the rulebase lacks) are positioned in the navigator file too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/diagnostic.hpp"
#include "common/limits.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::nav {

inline constexpr std::size_t kMaxNavigatorFileBytes = common::kMaxTextFileBytes;  // 16 MiB
inline constexpr std::size_t kMaxFeatures = 1000;

// ---------------------------------------------------------------------------------------------
// The feature catalogue: what a rulebase input can be computed from.

enum class FeatureKind {
  GoalBearing,     // bearing of the goal (the planner's sub-goal, else the target), rad, > 0 left
  GoalDistance,    // distance to that goal, m
  TargetBearing,   // bearing of the scenario's target, whatever the layers do
  TargetDistance,  // distance to the target
  Sector,          // a range sector's reading: clearance from the footprint's edge, m
  ForwardSpeed,    // measured forward speed u, m/s
  LateralSpeed,    // measured lateral speed v, m/s (> 0 to the left)
  YawRate,         // measured yaw rate r, rad/s
  PreviousOutput,  // a rulebase output's value at the previous navigation step
};

struct FeatureInfo {
  std::string_view name;  // as written in a navigator file ("goal_bearing")
  FeatureKind kind;
  std::string_view unit;
  std::string_view help;
};
std::span<const FeatureInfo> feature_catalogue();
std::string_view name_of(FeatureKind kind);

// A range sector: `rays` rays spread evenly over a cone of `cone_width` centred on `centre`
// (body frame, rad), both edges included; its reading is the smallest clearance from the
// footprint's edge along a ray within `range`, or `nothing_seen`. A value left out is the
// scenario's `sensors` value (the paper's 30 degrees, 7 rays, 2 m, 3 m by default).
struct SectorSpec {
  double centre = 0.0;
  std::optional<double> cone_width;
  std::optional<int> rays;
  std::optional<double> range;
  std::optional<double> nothing_seen;
};

// A sector with every value set.
struct SectorGeometry {
  double centre = 0.0;
  double cone_width = 0.5235987755982988;
  int rays = 7;
  double range = 2.0;
  double nothing_seen = 3.0;

  friend bool operator==(const SectorGeometry&, const SectorGeometry&) = default;
};
SectorGeometry resolve(const SectorSpec& spec, const SectorGeometry& defaults);

struct FeatureSpec {
  std::string input;  // the rulebase input it computes
  FeatureKind kind = FeatureKind::GoalBearing;
  SectorSpec sector;   // Sector
  std::string output;  // PreviousOutput: the rulebase output
  bool clamp = true;   // clamp the value to the input's range
};

// ---------------------------------------------------------------------------------------------
// Sensing and layers

// A planar scanning range finder at the reference point: `rays` rays over `fov` (centred on
// the heading; a full circle has no duplicate ray at the back), a new scan every `period`.
// Each ray reads the distance to its hit plus Gaussian noise of `noise_sigma`, or nothing.
struct ScannerSpec {
  bool enabled = false;
  double fov = 2.0 * 3.141592653589793;  // rad
  int rays = 360;
  double range = 6.0;         // m
  double noise_sigma = 0.01;  // m
  double period = 0.1;        // s
  std::uint64_t seed = 3;
};

// The occupancy grid (log-odds, Thrun, Burgard, Fox, Probabilistic Robotics, ch. 9): each ray
// lowers the cells it crosses by `miss` and raises the cell of its hit by `hit`; a cell is
// occupied above `occupied`. Obstacles are inflated: cells closer than `inflation` to an
// occupied cell are blocked for the planner, cells within `inflation + clearance` cost more.
struct MapSpec {
  bool enabled = false;
  double resolution = 0.1;  // m per cell
  double margin = 10.0;     // m around the box of start and target
  double hit = 0.85;        // log-odds added at a ray's hit
  double miss = -0.4;       // log-odds added along a ray before its hit
  double min_log_odds = -2.0;
  double max_log_odds = 3.5;
  double occupied = 0.6;            // log-odds above which a cell is occupied
  std::optional<double> inflation;  // m; default: the footprint's half width + 0.04 m
  double clearance = 0.6;           // m of extra cost beyond the inflation
  bool use_sectors = true;          // map the sectors' rays
  bool use_scanner = true;          // map the scanner's rays
  double max_ray_length = 0.0;      // m; 0: the sensor's range (no-hit rays clear up to it)
};

enum class PlannerAlgorithm { DStarLite, AStar };
std::string_view name_of(PlannerAlgorithm algorithm);

// A global planner on the map under the freespace assumption (unknown cells are free): D* Lite
// (Koenig & Likhachev 2002) repaired as the map changes, or A* run again when the map changes.
struct PlannerSpec {
  bool enabled = false;
  PlannerAlgorithm algorithm = PlannerAlgorithm::DStarLite;
  double lookahead = 1.2;          // m along the path: the sub-goal
  double clearance_weight = 4.0;   // extra cost per cell at the inflation's edge (quadratic decay)
  double unreachable_after = 3.0;  // s without a path before the run ends "unreachable"
  // s between plans: in between the robot follows its path, with the map's changes kept for the
  // next plan, unless one blocks the path (then at once); 0: every navigation step.
  double replan_period = 0.25;
};

// The recovery state machine (docs/navigation.md): when the robot made less than
// `min_progress` in `window`, or when a range reading straight ahead (within the footprint's
// width) is closer to its front edge than `stop_distance + speed x brake_time` (the guard), back
// off, replan from there, turn towards the path, go on. With the attempts used up, the guard
// still stops the robot short of what it would hit.
struct RecoverySpec {
  bool enabled = false;
  double window = 3.0;            // s
  double min_progress = 0.2;      // m
  double backoff_speed = 0.25;    // m/s
  double backoff_distance = 0.3;  // m
  double backoff_time = 2.0;      // s
  double turn_rate = 0.9;         // rad/s
  double turn_tolerance = 0.3;    // rad
  double turn_time = 4.0;         // s
  int max_attempts = 10;
  double stop_distance = 0.05;  // m
  double brake_time = 0.5;      // s
};

struct OutputSpec {
  std::string speed = "speed";       // the rulebase output that is the speed command
  std::string yaw_rate = "yawrate";  // the one that is the yaw-rate command
};

struct NavigatorSpec {
  std::string name;
  std::string description;
  std::string rulebase;             // resolved path; empty: the run's rulebase (--rulebase, the scenario's)
  std::vector<FeatureSpec> inputs;  // in file order
  OutputSpec outputs;
  ScannerSpec scanner;
  MapSpec map;
  PlannerSpec planner;
  RecoverySpec recovery;

  // Where it came from (diagnostics found later, e.g. when it meets its rulebase).
  std::string file;
  std::string text;
};

struct NavigatorLoad {
  std::optional<NavigatorSpec> spec;
  std::vector<common::Diagnostic> diagnostics;
  bool ok() const { return spec.has_value(); }
};

// Reads a navigator file; relative paths in it resolve against its folder.
NavigatorLoad load_navigator(const std::filesystem::path& file);
// Reads navigator text (an edited document, e.g. one a sweep set values in); `file_name` names
// it in diagnostics, relative paths resolve against `base_directory` (the current directory if
// empty).
NavigatorLoad parse_navigator(std::string_view text, const std::string& file_name,
                              const std::filesystem::path& base_directory = {});

// The navigator as JSON with every member (defaults filled in), paths relative to
// `paths_relative_to` when given. It reads back to the same navigator.
std::string to_json_text(const NavigatorSpec& spec, const std::filesystem::path& paths_relative_to = {});

// The paper's navigator (Rodic & Mester 2013, Sec. 3; scenarios/navigators/paper.json): the
// target's bearing as `course`, the four sectors front, back, right, left (the scenario's
// sensors) as the proximities, the measured forward speed as `motion`; no layers; no rulebase
// of its own. The default of every run that names no navigator.
NavigatorSpec paper_navigator();

// ---------------------------------------------------------------------------------------------
// The compiled navigator: a spec bound to a rulebase's variables (const, shared by every run).

struct BoundFeature {
  FeatureKind kind = FeatureKind::GoalBearing;
  std::size_t input = 0;  // the rulebase input's index
  double minimum = 0.0;   // the input's range (clamped to when `clamp`)
  double maximum = 0.0;
  bool clamp = true;
  std::size_t sector = 0;  // Sector: index into Navigator::sectors
  std::size_t output = 0;  // PreviousOutput: the rulebase output's index
};

struct Navigator {
  NavigatorSpec spec;
  std::vector<BoundFeature> features;     // one per spec input, in the same order
  std::vector<SectorSpec> sectors;        // the Sector features' sectors, in feature order
  std::vector<std::string> input_names;   // the rulebase's, in model order
  std::vector<std::string> output_names;  // the rulebase's, in model order
  std::size_t speed_output = 0;
  std::size_t yaw_rate_output = 0;
  std::string rulebase_name;  // the rulebase as named in messages

  std::size_t input_count() const { return input_names.size(); }
  std::size_t output_count() const { return output_names.size(); }
  bool has_layers() const { return spec.map.enabled || spec.planner.enabled || spec.recovery.enabled; }
};

struct NavigatorBind {
  std::optional<Navigator> navigator;
  std::vector<common::Diagnostic> diagnostics;
};

// Binds every feature to its rulebase input (by name) and the outputs: every input of the
// rulebase needs a feature, every feature an input the rulebase has. `rulebase_name` names the
// rulebase in the messages. Diagnostics are positioned in the navigator file.
NavigatorBind bind_navigator(const NavigatorSpec& spec, const fuzzy::EngineModel& model,
                             const std::string& rulebase_name);

}  // namespace fuzzynav::nav
