// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/generate_world.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "sim/detail/generate_internal.hpp"
#include "sim/grid_path.hpp"
#include "sim/world.hpp"

namespace fuzzynav::sim {
namespace {

constexpr std::array<std::pair<std::string_view, GeneratorKind>, 3> kGeneratorNames{
    {{"maze", GeneratorKind::Maze}, {"barn", GeneratorKind::Barn}, {"room", GeneratorKind::Room}}};

// Settings every generator shares, after each kind's own.
// clang-format off
const GeneratorSetting kCommonSettings[] = {
    {"min_gap", 1.2, Limits::between(0.45, 20.0), false, "m",
     "the narrowest passage the route to the target may have (solvability check)"},
    {"time_limit", 0.0, Limits::non_negative(1e5), false, "s",
     "the run's time limit; 0: 8 t_opt at the nominal speed, at least 30 s"},
    {"goal_radius", 0.3, Limits::between(0.05, 5.0), false, "m", "the goal disc's radius"},
    {"resolution", 0.05, Limits::between(0.01, 0.5), false, "m",
     "grid cell of the solvability check and the optimal path"},
};

const GeneratorSetting kMazeSettings[] = {
    {"rows", 4, Limits::between(1, 60), true, "", "cells north-south"},
    {"cols", 4, Limits::between(1, 60), true, "", "cells east-west"},
    {"corridor_width", 1.6, Limits::between(0.5, 10.0), false, "m", "width of a corridor (the cell pitch)"},
    {"braid", 0.0, Limits::between(0.0, 1.0), false, "",
     "fraction of dead ends opened into a neighbour (0: a perfect maze, 1: almost no dead ends)"},
};

const GeneratorSetting kBarnSettings[] = {
    {"rows", 24, Limits::between(2, 200), true, "", "cells of the obstacle field, south to north"},
    {"cols", 24, Limits::between(2, 200), true, "", "cells of the obstacle field, west to east"},
    {"cell", 0.3, Limits::between(0.05, 2.0), false, "m", "side of a cell"},
    {"fill", 0.45, Limits::between(0.0, 0.95), false, "", "probability that a cell starts filled"},
    {"smooth", 3, Limits::between(0, 50), true, "", "cellular-automaton smoothing iterations"},
    {"fill_threshold", 5, Limits::between(0, 9), true, "",
     "a cell becomes filled when at least this many of its 8 neighbours are filled"},
    {"clear_threshold", 4, Limits::between(0, 9), true, "",
     "a cell becomes empty when fewer than this many of its 8 neighbours are filled"},
    {"margin", 1.5, Limits::between(0.5, 20.0), false, "m",
     "free strip south (start) and north (target) of the field"},
};

const GeneratorSetting kRoomSettings[] = {
    {"width", 10.0, Limits::between(3.0, 200.0), false, "m", "room extent west to east"},
    {"height", 8.0, Limits::between(3.0, 200.0), false, "m", "room extent south to north"},
    {"count", 8, Limits::between(0, 2000), true, "", "number of obstacles"},
    {"min_size", 0.3, Limits::between(0.05, 20.0), false, "m", "smallest side of a box or diameter of a cylinder"},
    {"max_size", 1.5, Limits::between(0.05, 20.0), false, "m", "largest side of a box or diameter of a cylinder"},
    {"cylinder_fraction", 0.5, Limits::between(0.0, 1.0), false, "", "share of cylinders among the obstacles"},
    {"keep_clear", 1.0, Limits::between(0.3, 20.0), false, "m",
     "no obstacle comes closer than this to the start or the target"},
};
// clang-format on

std::vector<GeneratorSetting> with_common(std::span<const GeneratorSetting> own) {
  std::vector<GeneratorSetting> all(own.begin(), own.end());
  all.insert(all.end(), std::begin(kCommonSettings), std::end(kCommonSettings));
  return all;
}

// Candidates drawn before a generator gives up on a setting.
constexpr int kMaxAttempts = 1000;

std::string limits_description(const GeneratorSetting& s) {
  std::string text =
      "[" + detail::format_setting(s.limits.min) + ", " + detail::format_setting(s.limits.max) + "]";
  return s.integer ? "a whole number in " + text : "in " + text;
}

}  // namespace

std::span<const std::pair<std::string_view, GeneratorKind>> generator_names() { return kGeneratorNames; }

std::string_view name_of(GeneratorKind kind) {
  for (const auto& [name, value] : kGeneratorNames)
    if (value == kind) return name;
  return "?";
}

std::optional<GeneratorKind> generator_kind(std::string_view name) {
  for (const auto& [n, value] : kGeneratorNames)
    if (n == name) return value;
  return std::nullopt;
}

std::span<const GeneratorSetting> generator_settings(GeneratorKind kind) {
  static const std::vector<GeneratorSetting> maze = with_common(kMazeSettings);
  static const std::vector<GeneratorSetting> barn = with_common(kBarnSettings);
  static const std::vector<GeneratorSetting> room = with_common(kRoomSettings);
  switch (kind) {
    case GeneratorKind::Maze:
      return maze;
    case GeneratorKind::Barn:
      return barn;
    case GeneratorKind::Room:
      return room;
  }
  return {};
}

std::optional<std::string> setting_error(GeneratorKind kind, std::string_view name, double value) {
  for (const GeneratorSetting& s : generator_settings(kind)) {
    if (s.name != name) continue;
    if (!std::isfinite(value) || value < s.limits.min || value > s.limits.max ||
        (s.integer && value != std::floor(value)))
      return "setting \"" + std::string(name) + "\" must be " + limits_description(s) + ", got " +
             detail::format_setting(value);
    return std::nullopt;
  }
  std::string known;
  for (const GeneratorSetting& s : generator_settings(kind))
    known += (known.empty() ? "" : ", ") + std::string(s.name);
  return "the " + std::string(name_of(kind)) + " generator has no setting \"" + std::string(name) +
         "\" (settings: " + known + ")";
}

std::optional<std::string> settings_conflict(GeneratorKind kind,
                                             const std::vector<std::pair<std::string, double>>& settings) {
  for (const auto& [name, value] : settings)
    if (const auto error = setting_error(kind, name, value)) return error;
  const detail::SettingValues values(kind, settings);
  switch (kind) {
    case GeneratorKind::Maze:
      return detail::maze_settings_conflict(values);
    case GeneratorKind::Barn:
      return detail::barn_settings_conflict(values);
    case GeneratorKind::Room:
      return detail::room_settings_conflict(values);
  }
  return std::nullopt;
}

namespace detail {

std::string format_setting(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

SettingValues::SettingValues(GeneratorKind kind, const std::vector<std::pair<std::string, double>>& given) {
  for (const auto& [name, value] : given)
    if (const auto error = setting_error(kind, name, value)) throw GeneratorError(*error);
  for (const GeneratorSetting& s : generator_settings(kind)) {
    double value = s.default_value;
    for (const auto& [name, v] : given)
      if (name == s.name) value = v;  // the last one given wins
    values_.emplace_back(std::string(s.name), value);
  }
}

double SettingValues::operator[](std::string_view name) const {
  for (const auto& [n, value] : values_)
    if (n == name) return value;
  throw GeneratorError("internal: no generator setting \"" + std::string(name) + "\"");
}

}  // namespace detail

namespace {

struct Checked {
  std::optional<std::string> failure;
  std::optional<OptimalPath> path;
};

// The checks of world_check_failure and, when they pass, the optimal path, on one grid.
Checked check_and_plan(const Scenario& scenario, const Footprint& footprint, double min_gap,
                       double resolution, bool plan) {
  Checked result;
  // The grid first: it rejects most failed candidates, and costs less than the World's R-tree.
  const double path_clearance = footprint.bounding_radius();
  const double needed = std::max(0.5 * min_gap, path_clearance);
  const ClearanceGrid grid(scenario, resolution, needed + 2.0 * resolution);
  if (!grid_reachable(grid, scenario.start.pose().position(), scenario.target, 0.5 * min_gap)) {
    result.failure = "no route from the start to the target keeps " + detail::format_setting(0.5 * min_gap) +
                     " m (min_gap / 2) from every wall and obstacle";
    return result;
  }
  const World world(scenario);
  constexpr double kStartMargin = 0.05;  // m: the start pose is not touching anything
  if (world.clearance(scenario.start.pose(), footprint, 1.0) < kStartMargin) {
    result.failure = "the robot's footprint at the start is within 5 cm of a wall or obstacle";
    return result;
  }
  if (!plan) return result;
  const auto path =
      grid_shortest_path(grid, scenario.start.pose().position(), scenario.target, path_clearance);
  if (!path) {  // cannot happen: a route with the larger clearance exists
    result.failure = "no shortest path found";
    return result;
  }
  OptimalPath optimal;
  optimal.points = path->points;
  optimal.length_m = std::max(0.0, path->length - scenario.goal_radius);
  result.path = std::move(optimal);
  return result;
}

double auto_time_limit(double optimal_length) {
  const double seconds = std::max(30.0, 8.0 * optimal_length / kNominalSpeed);
  return 5.0 * std::ceil(seconds / 5.0);
}

}  // namespace

std::optional<std::string> world_check_failure(const Scenario& scenario, const Footprint& footprint,
                                               double min_gap, double resolution) {
  return check_and_plan(scenario, footprint, min_gap, resolution, false).failure;
}

std::optional<OptimalPath> optimal_path(const Scenario& scenario, const Footprint& footprint,
                                        double resolution) {
  const double clearance = footprint.bounding_radius();
  const ClearanceGrid grid(scenario, resolution, clearance + 2.0 * resolution);
  const auto path = grid_shortest_path(grid, scenario.start.pose().position(), scenario.target, clearance);
  if (!path) return std::nullopt;
  return OptimalPath{path->points, std::max(0.0, path->length - scenario.goal_radius)};
}

std::optional<double> stored_optimal_path_length(const Scenario& scenario) {
  if (scenario.metadata.empty()) return std::nullopt;
  const nlohmann::json metadata = nlohmann::json::parse(scenario.metadata, nullptr, false);
  if (!metadata.is_object()) return std::nullopt;
  const auto found = metadata.find("optimal_path_length_m");
  if (found == metadata.end() || !found->is_number()) return std::nullopt;
  const double value = found->get<double>();
  if (!std::isfinite(value) || value < 0.0) return std::nullopt;
  return value;
}

GeneratedWorld generate_world(const GeneratorRequest& request) {
  const detail::SettingValues settings(request.kind, request.settings);
  Random random(request.seed);
  const double min_gap = settings["min_gap"];
  const double resolution = settings["resolution"];
  std::string last_failure;
  for (int attempt = 1; attempt <= kMaxAttempts; ++attempt) {
    detail::Candidate candidate;
    switch (request.kind) {
      case GeneratorKind::Maze:
        candidate = detail::maze_candidate(random, settings);
        break;
      case GeneratorKind::Barn:
        candidate = detail::barn_candidate(random, settings);
        break;
      case GeneratorKind::Room:
        candidate = detail::room_candidate(random, settings);
        break;
    }
    Scenario scenario;
    scenario.name = std::string(name_of(request.kind)) + "_" + std::to_string(request.seed);
    scenario.description = candidate.description + " (seed " + std::to_string(request.seed) + ")";
    scenario.walls = std::move(candidate.walls);
    scenario.obstacles = std::move(candidate.obstacles);
    scenario.start = candidate.start;
    scenario.target = candidate.target;
    scenario.goal_radius = settings["goal_radius"];
    Checked checked;
    try {
      checked = check_and_plan(scenario, request.footprint, min_gap, resolution, true);
    } catch (const std::invalid_argument& e) {  // the grid would be too large
      throw GeneratorError(std::string(name_of(request.kind)) + " world with seed " +
                           std::to_string(request.seed) + ": " + e.what());
    }
    if (checked.failure) {
      last_failure = *checked.failure;
      continue;
    }
    GeneratedWorld world;
    world.attempts = attempt;
    world.optimal_path_length_m = detail::to_mm(checked.path->length_m);
    for (Vec2 p : checked.path->points) world.optimal_path.push_back(detail::to_mm(p));
    const double time_limit = settings["time_limit"];
    scenario.timing.time_limit = time_limit > 0.0 ? time_limit : auto_time_limit(world.optimal_path_length_m);

    nlohmann::ordered_json metadata = nlohmann::ordered_json::object();
    metadata["generator"] = std::string(name_of(request.kind));
    metadata["seed"] = request.seed;
    nlohmann::ordered_json values = nlohmann::ordered_json::object();
    for (const GeneratorSetting& s : generator_settings(request.kind)) {
      const double v = settings[s.name];
      if (s.integer)
        values[std::string(s.name)] = static_cast<std::int64_t>(std::llround(v));
      else
        values[std::string(s.name)] = v;
    }
    metadata["settings"] = std::move(values);
    metadata["attempts"] = attempt;
    metadata["optimal_path_length_m"] = world.optimal_path_length_m;
    const double straight = std::max(
        0.0, detail::distance(scenario.target, scenario.start.pose().position()) - scenario.goal_radius);
    metadata["straight_line_m"] = detail::to_mm(straight);
    metadata["tortuosity"] =
        straight > 0.0 ? std::round(1000.0 * world.optimal_path_length_m / straight) / 1000.0 : 1.0;
    metadata["path_clearance_m"] = detail::to_mm(request.footprint.bounding_radius());
    nlohmann::ordered_json path = nlohmann::ordered_json::array();
    for (Vec2 p : world.optimal_path) path.push_back(nlohmann::ordered_json::array({p.x, p.y}));
    metadata["optimal_path"] = std::move(path);
    scenario.metadata = metadata.dump();
    world.scenario = std::move(scenario);
    return world;
  }
  throw GeneratorError("no " + std::string(name_of(request.kind)) + " world with seed " +
                       std::to_string(request.seed) + " passed the checks in " +
                       std::to_string(kMaxAttempts) + " attempts (last: " + last_failure +
                       "); make the world easier");
}

}  // namespace fuzzynav::sim
