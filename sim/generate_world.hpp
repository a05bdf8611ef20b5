// SPDX-License-Identifier: GPL-3.0-or-later
// Seeded generators of benchmark worlds (docs/benchmarks.md): corridor mazes, BARN-style
// cellular-automaton obstacle fields (Perille et al. 2020, "Benchmarking Metric Ground
// Navigation") and rooms with boxes and cylinders. Each world is a complete scenario that loads
// with load_scenario, puts the robot's footprint clear of everything at the start, and has a
// path to the target that keeps `min_gap / 2` from every wall and obstacle (so every passage on
// it is at least `min_gap` wide). A candidate that fails this is rejected and the generator
// draws the next one from the same random stream, so a seed always gives the same world.
//
// Every random number comes from sim::Random (xoshiro256**) and every coordinate is rounded to
// a millimetre, so a seed gives byte-identical JSON on every platform.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/geometry.hpp"
#include "sim/scenario.hpp"

namespace fuzzynav::sim {

enum class GeneratorKind { Maze, Barn, Room };

std::span<const std::pair<std::string_view, GeneratorKind>> generator_names();  // "maze", "barn", "room"
std::string_view name_of(GeneratorKind kind);
std::optional<GeneratorKind> generator_kind(std::string_view name);

// The reference speed of the BARN score, t_opt = optimal path length / nominal speed: the
// free-space cruise speed of the paper's rulebase (rulebases/rodic_mester.fll: with every
// proximity "nothing seen" and the target straight ahead, speed(motion = v) = v at 1.2365 m/s).
// Suites may state another (docs/benchmarks.md); generators use it for their default time limit.
inline constexpr double kNominalSpeed = 1.24;  // m/s

// One numeric setting of a generator. In a suite it is written "name": value; on the command
// line --name-with-dashes VALUE.
struct GeneratorSetting {
  std::string_view name;
  double default_value = 0.0;
  Limits limits;
  bool integer = false;
  std::string_view unit;  // e.g. "m"; empty for counts and fractions
  std::string_view help;
};

// The settings a generator takes: its own, then those every generator shares (min_gap,
// time_limit, goal_radius, resolution).
std::span<const GeneratorSetting> generator_settings(GeneratorKind kind);

// Why a value cannot be given to a setting (unknown name, not a whole number, out of range),
// or nullopt when it can.
std::optional<std::string> setting_error(GeneratorKind kind, std::string_view name, double value);

// Why settings that are each valid (setting_error) cannot give a world together: a room's
// min_size above its max_size, a maze corridor narrower than min_gap, ...; or nullopt. Checked
// by generate_world too; the command line and the suite reader check it before generating.
std::optional<std::string> settings_conflict(GeneratorKind kind,
                                             const std::vector<std::pair<std::string, double>>& settings);

struct GeneratorRequest {
  GeneratorKind kind = GeneratorKind::Maze;
  std::uint64_t seed = 1;
  std::vector<std::pair<std::string, double>> settings;  // by name; the others take their defaults
  Footprint footprint;                                   // of the robot the world is checked for
};

struct GeneratedWorld {
  Scenario scenario;  // metadata: generator, seed, settings, attempts, optimal path (below)
  std::vector<Vec2> optimal_path;
  double optimal_path_length_m = 0.0;  // from the start to the goal disc
  int attempts = 1;                    // candidates drawn until one passed the checks
};

struct GeneratorError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws GeneratorError for a bad setting or when no candidate passes the checks within the
// attempt limit (e.g. a fill fraction so high that no field is crossable).
GeneratedWorld generate_world(const GeneratorRequest& request);

// The shortest path of the robot's reference point from the start to the goal disc (its length
// stops `goal_radius` short of the target), keeping `footprint.bounding_radius()` from every
// wall and obstacle, so that the robot may turn on the spot anywhere along it. Grid A* at
// `resolution` (sim/grid_path.hpp). nullopt when there is none.
struct OptimalPath {
  std::vector<Vec2> points;
  double length_m = 0.0;
};
std::optional<OptimalPath> optimal_path(const Scenario& scenario, const Footprint& footprint,
                                        double resolution = 0.05);

// The optimal path length a generator stored in the scenario's metadata
// ("optimal_path_length_m"), if any.
std::optional<double> stored_optimal_path_length(const Scenario& scenario);

// The checks every generated world passes, for any scenario: the footprint at the start is at
// least 5 cm from everything, and a path to the target keeps `min_gap / 2` from everything.
// Returns why not, or nullopt.
std::optional<std::string> world_check_failure(const Scenario& scenario, const Footprint& footprint,
                                               double min_gap, double resolution = 0.05);

}  // namespace fuzzynav::sim
