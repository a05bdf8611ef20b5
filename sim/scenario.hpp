// SPDX-License-Identifier: GPL-3.0-or-later
// A scenario: the world (walls, obstacles, ground zones), the robot's start and target, the
// files of the vehicle and the rulebase, the controller, the sensors, noise, timing and the
// end conditions of a closed-loop run. Format: docs/scenario-format.md, schema:
// docs/scenario.schema.json.
//
// One struct tree, each level with one `serialize(visitor)` that lists its fields once: the
// JSON reader (with JSON-path diagnostics), the writer (`--dump-scenario`) and the defaults all
// come from it. nlohmann-json stays inside scenario.cpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "common/limits.hpp"
#include "dsl/diagnostic.hpp"
#include "sim/geometry.hpp"

namespace fuzzynav::sim {

// The accepted values of a number field, checked by the reader (every bound inclusive unless
// marked open). Non-finite values are always refused.
struct Limits {
  double min = -std::numeric_limits<double>::max();
  double max = std::numeric_limits<double>::max();
  bool min_open = false;
  bool max_open = false;

  static constexpr Limits any() { return {}; }
  static constexpr Limits positive(double max = std::numeric_limits<double>::max()) {
    return {0.0, max, true, false};
  }
  static constexpr Limits non_negative(double max = std::numeric_limits<double>::max()) {
    return {0.0, max, false, false};
  }
  static constexpr Limits between(double min, double max) { return {min, max, false, false}; }
};

// Field options for the visitors: `required` fields must be present in the file.
struct Field {
  Limits limits = Limits::any();
  bool required = false;
};

// Geometric bounds on what a scenario may hold (issue 10: bad input is refused, not processed
// until memory runs out). Documented in docs/scenario-format.md.
inline constexpr std::size_t kMaxScenarioFileBytes = 64u << 20;  // 64 MiB
inline constexpr std::size_t kMaxArrayElements = 200'000;        // points, walls, obstacles, zones
inline constexpr double kMaxCoordinate = 1.0e6;                  // m
inline constexpr int kMaxNestingDepth = common::kMaxJsonDepth;   // 64, of JSON arrays and objects

enum class ControllerKind { Kinematic, Dynamic };
enum class EngineKind { Native, Fuzzylite };
// The physics integrator of a run: the vehicle file's, or one of the vehicle model's two.
enum class IntegratorChoice { Vehicle, Rk4, SemiImplicitEuler };

std::span<const std::pair<std::string_view, ControllerKind>> controller_names();  // "kinematic", "dynamic"
std::span<const std::pair<std::string_view, EngineKind>> engine_names();          // "native", "fuzzylite"
std::span<const std::pair<std::string_view, IntegratorChoice>>
integrator_names();  // "vehicle", "rk4", "semi-implicit-euler"
std::string_view name_of(ControllerKind kind);
std::string_view name_of(EngineKind kind);
std::string_view name_of(IntegratorChoice kind);

struct StartPose {
  double x = 0.0;        // m
  double y = 0.0;        // m
  double heading = 0.0;  // rad, counter-clockwise from +x

  Pose2 pose() const { return {x, y, heading}; }

  template <class V>
  void serialize(V& v) {
    v("x", x, Field{Limits::between(-kMaxCoordinate, kMaxCoordinate), true});
    v("y", y, Field{Limits::between(-kMaxCoordinate, kMaxCoordinate), true});
    v("heading", heading, Field{Limits::between(-100.0, 100.0)});
  }
};

// A wall: a polyline of at least two points (two-sided: the robot may meet it from either side).
// `closed` joins the last point to the first.
struct Wall {
  std::vector<Vec2> points;
  bool closed = false;

  template <class V>
  void serialize(V& v) {
    v("points", points, Field{{}, true});
    v("closed", closed);
  }
};

// Obstacles are solids of any orientation. A rectangle is centred on `center`, `size` =
// {length along its own x-axis, width along its y-axis}, turned by `angle` (rad, CCW).
struct RectangleObstacle {
  static constexpr std::string_view kType = "rectangle";
  Vec2 center;
  Vec2 size{1.0, 1.0};
  double angle = 0.0;

  template <class V>
  void serialize(V& v) {
    v("center", center, Field{{}, true});
    v("size", size, Field{{}, true});
    v("angle", angle, Field{Limits::between(-100.0, 100.0)});
  }
};

struct CircleObstacle {
  static constexpr std::string_view kType = "circle";
  Vec2 center;
  double radius = 0.1;  // m

  template <class V>
  void serialize(V& v) {
    v("center", center, Field{{}, true});
    v("radius", radius, Field{Limits::positive(kMaxCoordinate), true});
  }
};

// A simple polygon (convex or not), at least three points, either winding.
struct PolygonObstacle {
  static constexpr std::string_view kType = "polygon";
  std::vector<Vec2> points;

  template <class V>
  void serialize(V& v) {
    v("points", points, Field{{}, true});
  }
};

using Obstacle = std::variant<RectangleObstacle, CircleObstacle, PolygonObstacle>;

// Tire-ground conditions. The slope is a tilted plane: `slope` is its steepest inclination
// (rad) and `slope_direction` the world azimuth (rad) of the uphill direction.
struct Ground {
  double mu = 0.75;                  // peak tire-ground friction (the paper's mu)
  double rolling_resistance = 0.02;  // f_r, dimensionless (Table A1)
  double slope = 0.0;                // rad
  double slope_direction = 0.0;      // rad

  friend bool operator==(const Ground&, const Ground&) = default;

  template <class V>
  void serialize(V& v) {
    v("mu", mu, Field{Limits::positive(2.0)});
    v("rolling_resistance", rolling_resistance, Field{Limits::between(0.0, 0.5)});
    v("slope", slope, Field{Limits::between(0.0, 0.6)});
    v("slope_direction", slope_direction, Field{Limits::between(-100.0, 100.0)});
  }
};

// A ground zone: a polygon with its own ground. A property left out takes the scenario's
// `ground` value (the loader resolves it, so after loading all four are set). Where zones
// overlap, the one listed last applies.
struct GroundZone {
  std::string name;
  std::vector<Vec2> polygon;
  std::optional<double> mu;
  std::optional<double> rolling_resistance;
  std::optional<double> slope;
  std::optional<double> slope_direction;

  // The zone's ground once resolved (unset properties taken from `base`).
  Ground ground(const Ground& base = {}) const {
    return {mu.value_or(base.mu), rolling_resistance.value_or(base.rolling_resistance),
            slope.value_or(base.slope), slope_direction.value_or(base.slope_direction)};
  }

  template <class V>
  void serialize(V& v) {
    v("name", name);
    v("polygon", polygon, Field{{}, true});
    v("mu", mu, Field{Limits::positive(2.0)});
    v("rolling_resistance", rolling_resistance, Field{Limits::between(0.0, 0.5)});
    v("slope", slope, Field{Limits::between(0.0, 0.6)});
    v("slope_direction", slope_direction, Field{Limits::between(-100.0, 100.0)});
  }
};

// Four range-sensor sectors (front, back, right, left), each a cone of `cone_width` centred on
// 0, pi, -pi/2, +pi/2 from the heading, sampled by `rays_per_sector` rays spread evenly over
// the cone (edges included). Distances are measured from the footprint's edge along each ray;
// a sector that sees nothing within `range` reports `nothing_seen` (the navigator's range
// maximum: sensors see 2 m, the membership functions span 0-3 m, PAPER-NOTES).
struct SensorSetup {
  double cone_width = 0.5235987755982988;  // rad (30 degrees, a typical sonar beam)
  int rays_per_sector = 7;
  double range = 2.0;         // m (paper, Sec. 4 assumption v)
  double nothing_seen = 3.0;  // m
  double noise_sigma = 0.0;   // m, Gaussian noise added to each sector's reading
  std::uint64_t seed = 1;

  template <class V>
  void serialize(V& v) {
    v("cone_width", cone_width, Field{{0.0, 3.141592653589793, true, false}});
    v("rays_per_sector", rays_per_sector, Field{Limits::between(1, 1000)});
    v("range", range, Field{Limits::positive(100.0)});
    v("nothing_seen", nothing_seen, Field{Limits::positive(100.0)});
    v("noise_sigma", noise_sigma, Field{Limits::non_negative(10.0)});
    v("seed", seed);
  }
};

// Noise on what the navigator is told of the robot's own state (the paper assumes accurate
// localisation, Sec. 4 assumption iii; zero by default).
struct LocalisationSetup {
  double position_sigma = 0.0;  // m, on x and y
  double heading_sigma = 0.0;   // rad
  double speed_sigma = 0.0;     // m/s, on the measured forward speed (the `motion` input)
  std::uint64_t seed = 2;

  template <class V>
  void serialize(V& v) {
    v("position_sigma", position_sigma, Field{Limits::non_negative(10.0)});
    v("heading_sigma", heading_sigma, Field{Limits::non_negative(3.2)});
    v("speed_sigma", speed_sigma, Field{Limits::non_negative(10.0)});
    v("seed", seed);
  }
};

// The physics step a run or `drive --dt` may take: below 10 us a run of minutes takes hours
// (and the step count of a long run no longer fits), above 0.1 s the model is meaningless; with a
// controller also at most control::kControlPeriod (5 ms, checked by the reader).
inline constexpr double kMinPhysicsStep = 1e-5;  // s
inline constexpr double kMaxPhysicsStep = 0.1;   // s

struct Timing {
  double physics_step = 0.001;      // s
  double navigation_period = 0.05;  // s, a whole multiple of physics_step
  double time_limit = 120.0;        // s of simulated time
  IntegratorChoice integrator = IntegratorChoice::Vehicle;

  // navigation_period / physics_step, rounded (the loader checks it is a whole number).
  long physics_steps_per_navigation() const;

  template <class V>
  void serialize(V& v) {
    v("physics_step", physics_step, Field{Limits::between(kMinPhysicsStep, kMaxPhysicsStep)});
    v("navigation_period", navigation_period, Field{Limits::between(1e-4, 10.0)});
    v("time_limit", time_limit, Field{Limits::positive(1e6)});
    v("integrator", integrator);
  }
};

// A run ends as "stuck" when the robot's reference point stayed within `min_displacement` of
// where it was `window` seconds earlier (no progress: blocked, or turning on the spot).
struct StuckDetection {
  bool enabled = true;
  double window = 10.0;           // s
  double min_displacement = 0.1;  // m

  template <class V>
  void serialize(V& v) {
    v("enabled", enabled);
    v("window", window, Field{Limits::positive(1e6)});
    v("min_displacement", min_displacement, Field{Limits::non_negative(1e3)});
  }
};

struct Scenario {
  std::string name;
  std::string description;
  // Paths as resolved by the loader: relative paths in the file are relative to the scenario
  // file's folder. Empty `vehicle` = the built-in Table A1 parameters; empty `rulebase` = the
  // navigator's (else a run needs --rulebase); empty `navigator` = the paper's navigator
  // (nav::paper_navigator, scenarios/navigators/paper.json).
  std::string vehicle;
  std::string rulebase;
  std::string navigator;
  ControllerKind controller = ControllerKind::Dynamic;
  EngineKind engine = EngineKind::Native;
  StartPose start;
  Vec2 target;
  double goal_radius = 0.3;  // m, reached when the reference point is this close to the target
  std::vector<Wall> walls;
  std::vector<Obstacle> obstacles;
  Ground ground;  // everywhere outside the zones
  std::vector<GroundZone> zones;
  SensorSetup sensors;
  LocalisationSetup localisation;
  Timing timing;
  StuckDetection stuck;
  std::string metadata;  // a free JSON object (compact text) kept as is, e.g. for generators

  template <class V>
  void serialize(V& v) {
    v("name", name);
    v("description", description);
    v("vehicle", vehicle);
    v("rulebase", rulebase);
    v("navigator", navigator);
    v("controller", controller);
    v("engine", engine);
    v("start", start, Field{{}, true});
    v("target", target, Field{{}, true});
    v("goal_radius", goal_radius, Field{Limits::positive(1e3)});
    v("walls", walls);
    v("obstacles", obstacles);
    v("ground", ground);
    v("zones", zones);
    v("sensors", sensors);
    v("localisation", localisation);
    v("timing", timing);
    v("stuck", stuck);
    v.metadata("metadata", metadata);
  }
};

// What a reader returns: the scenario, or the diagnostics explaining why there is none. Every
// diagnostic names the file, the JSON path (dsl::Diagnostic::json_path) and, where the path
// exists in the text, its line and column.
struct ScenarioLoad {
  std::optional<Scenario> scenario;
  std::vector<dsl::Diagnostic> diagnostics;
};

// Reads a scenario file. Relative paths inside it resolve against the file's folder.
ScenarioLoad load_scenario(const std::filesystem::path& file);

// Reads scenario text; `file_name` is used in diagnostics, relative paths resolve against
// `base_directory` (the current directory if empty).
ScenarioLoad parse_scenario(std::string_view text, const std::string& file_name,
                            const std::filesystem::path& base_directory = {});

// An error about the scenario member at `pointer` ("/start") of the file `file`, positioned at
// its line and column: the file is read again (bounded) to find it. Without a readable file
// (a generated world) the diagnostic names the member by its JSON path only.
dsl::Diagnostic scenario_error_at(const std::string& file, const std::string& pointer, std::string message);

// The scenario as JSON text with every field (defaults included), in the order of
// `serialize`. File paths are written relative to `paths_relative_to` when it is given
// (so the file loads again from there), as stored otherwise.
std::string to_json_text(const Scenario& scenario, const std::filesystem::path& paths_relative_to = {});

}  // namespace fuzzynav::sim
