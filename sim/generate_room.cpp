// SPDX-License-Identifier: GPL-3.0-or-later
// The room generator: a width x height room with `count` obstacles, each a box (random sides in
// [min_size, max_size], random orientation) or, with probability `cylinder_fraction`, a cylinder
// (random diameter in the same range), placed uniformly inside the room (its bounding circle within
// the walls) but never within `keep_clear` of the start or the target. The start is 1 m from the west wall,
// the target 1 m from the east wall, each at a random height; the robot starts facing the target.
#include <cmath>
#include <numbers>

#include "sim/detail/generate_internal.hpp"

namespace fuzzynav::sim::detail {

constexpr double kSideDistance = 1.0;  // m from the west / east wall to the start / target

std::optional<std::string> room_settings_conflict(const SettingValues& settings) {
  const double min_size = settings["min_size"], max_size = settings["max_size"];
  if (min_size > max_size)
    return "a room's min_size (" + format_setting(min_size) + " m) must not exceed max_size (" +
           format_setting(max_size) + " m)";
  const double width = to_mm(settings["width"]), height = to_mm(settings["height"]);
  if (height < 2.0 * kSideDistance || width < 2.0 * kSideDistance + 1.0)
    return "a room must be at least 3 m wide and 2 m high";
  return std::nullopt;
}

Candidate room_candidate(Random& random, const SettingValues& settings) {
  if (const auto conflict = room_settings_conflict(settings)) throw GeneratorError(*conflict);
  const double width = to_mm(settings["width"]), height = to_mm(settings["height"]);
  const double min_size = settings["min_size"], max_size = settings["max_size"];
  const double keep_clear = settings["keep_clear"];

  Candidate candidate;
  candidate.walls.push_back({{{0.0, 0.0}, {width, 0.0}, {width, height}, {0.0, height}}, true});
  const Vec2 start = to_mm(Vec2{kSideDistance, uniform(random, kSideDistance, height - kSideDistance)});
  const Vec2 target =
      to_mm(Vec2{width - kSideDistance, uniform(random, kSideDistance, height - kSideDistance)});
  const Vec2 towards = target - start;
  candidate.start = {start.x, start.y, to_mm(std::atan2(towards.y, towards.x))};
  candidate.target = target;

  const int count = settings.integer("count");
  const double cylinder_fraction = settings["cylinder_fraction"];
  int cylinders = 0;
  for (int k = 0; k < count; ++k) {
    const bool cylinder = random.uniform() < cylinder_fraction;
    const double a = to_mm(uniform(random, min_size, max_size));
    const double b = cylinder ? a : to_mm(uniform(random, min_size, max_size));
    const double angle =
        cylinder ? 0.0 : to_mm(uniform(random, -0.5 * std::numbers::pi, 0.5 * std::numbers::pi));
    const double radius = to_mm(0.5 * a);                                     // of a cylinder
    const double reach = cylinder ? radius : 0.5 * std::sqrt(a * a + b * b);  // bounding circle
    // Up to 100 places per obstacle; one that finds no place clear of the start and target is
    // left out (a crowded room then holds fewer obstacles than `count`).
    for (int tries = 0; tries < 100; ++tries) {
      // Inside the room: the bounding circle within the walls (where it fits at all); margins in
      // whole millimetres, so that rounding the centre cannot push it out.
      const double x_margin = std::ceil(1000.0 * std::min(reach, 0.5 * width)) / 1000.0;
      const double y_margin = std::ceil(1000.0 * std::min(reach, 0.5 * height)) / 1000.0;
      const Vec2 centre = to_mm(
          Vec2{uniform(random, x_margin, width - x_margin), uniform(random, y_margin, height - y_margin)});
      if (distance(centre, start) < keep_clear + reach || distance(centre, target) < keep_clear + reach)
        continue;
      if (cylinder) {
        candidate.obstacles.emplace_back(CircleObstacle{centre, radius});
        ++cylinders;
      } else {
        candidate.obstacles.emplace_back(RectangleObstacle{centre, {a, b}, angle});
      }
      break;
    }
  }
  candidate.description = "room of " + format_setting(width) + " m x " + format_setting(height) + " m with " +
                          std::to_string(candidate.obstacles.size() - static_cast<std::size_t>(cylinders)) +
                          " boxes and " + std::to_string(cylinders) + " cylinders";
  return candidate;
}

}  // namespace fuzzynav::sim::detail
