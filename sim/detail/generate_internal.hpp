// SPDX-License-Identifier: GPL-3.0-or-later
// What the three generators share inside sim/ (not installed): their settings as looked up by
// name, the candidate world each draws, and millimetre rounding.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/generate_world.hpp"
#include "sim/random.hpp"

namespace fuzzynav::sim::detail {

// The resolved settings of one request: every setting of the kind, defaults filled in.
class SettingValues {
 public:
  SettingValues(GeneratorKind kind, const std::vector<std::pair<std::string, double>>& given);
  double operator[](std::string_view name) const;  // throws GeneratorError for an unknown name
  int integer(std::string_view name) const { return static_cast<int>(std::lround((*this)[name])); }
  const std::vector<std::pair<std::string, double>>& all() const { return values_; }

 private:
  std::vector<std::pair<std::string, double>> values_;
};

// One candidate world before the checks.
struct Candidate {
  std::vector<Wall> walls;
  std::vector<Obstacle> obstacles;
  StartPose start;
  Vec2 target;
  std::string description;
};

// Why settings that are each in range cannot give a valid world together (min_size above
// max_size, a corridor narrower than min_gap, ...), or nullopt.
std::optional<std::string> maze_settings_conflict(const SettingValues& settings);
std::optional<std::string> barn_settings_conflict(const SettingValues& settings);
std::optional<std::string> room_settings_conflict(const SettingValues& settings);

// Each draws one candidate from `random` (a rejected candidate is followed by the next draw from
// the same stream). Throw GeneratorError for settings that can never give a valid world.
Candidate maze_candidate(Random& random, const SettingValues& settings);
Candidate barn_candidate(Random& random, const SettingValues& settings);
Candidate room_candidate(Random& random, const SettingValues& settings);

// Rounded to the millimetre (generated coordinates are written with few digits, and a value
// computed with a libm function that differs in its last bit still prints the same).
inline double to_mm(double value) { return std::round(value * 1000.0) / 1000.0; }
inline Vec2 to_mm(Vec2 p) { return {to_mm(p.x), to_mm(p.y)}; }

// The distance with std::sqrt (correctly rounded on every platform; std::hypot need not be).
inline double distance(Vec2 a, Vec2 b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y));
}

// Uniform in [low, high).
inline double uniform(Random& random, double low, double high) {
  return low + (high - low) * random.uniform();
}
// Uniform integer in [0, count).
inline int uniform_index(Random& random, int count) {
  const int k = static_cast<int>(random.uniform() * count);
  return k < count ? k : count - 1;
}

std::string format_setting(double value);  // "4", "1.6", "0.25"

}  // namespace fuzzynav::sim::detail
