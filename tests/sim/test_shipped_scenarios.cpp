// SPDX-License-Identifier: GPL-3.0-or-later
// Every scenario shipped in scenarios/ loads, starts the robot free of any wall and obstacle,
// and puts the start and the target inside the walls.
#include <catch2/catch.hpp>

#include <filesystem>

#include "sim/scenario.hpp"
#include "sim/world.hpp"

using namespace fuzzynav::sim;
namespace fs = std::filesystem;

namespace {
std::vector<fs::path> shipped_scenarios() {
  std::vector<fs::path> files;
  const fs::path root = fs::path(FUZZYNAV_SOURCE_DIR) / "scenarios";
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    // vehicles/ holds vehicle files, suites/ benchmark suites, navigators/ navigators: not scenarios.
    if (it->is_directory() && (it->path().filename() == "vehicles" || it->path().filename() == "suites" ||
                               it->path().filename() == "navigators")) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && it->path().extension() == ".json") files.push_back(it->path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Enclosed: rays in 32 directions all meet a wall or obstacle within the world's extent.
bool enclosed(const World& world, Vec2 point) {
  const Bounds b = world.bounds();
  const double reach = 2.0 * std::hypot(b.max.x - b.min.x, b.max.y - b.min.y) + 1.0;
  for (int i = 0; i < 32; ++i)
    if (!world.cast_ray(point, unit_vector(2 * std::numbers::pi * i / 32), reach)) return false;
  return true;
}

bool inside_an_obstacle(const Scenario& s, Vec2 point) {
  for (const Obstacle& o : s.obstacles) {
    if (const auto* c = std::get_if<CircleObstacle>(&o)) {
      if (length(point - c->center) <= c->radius) return true;
    } else if (const auto* r = std::get_if<RectangleObstacle>(&o)) {
      const Vec2 local = rotate(point - r->center, -r->angle);
      if (std::abs(local.x) <= 0.5 * r->size.x && std::abs(local.y) <= 0.5 * r->size.y) return true;
    } else if (const auto* p = std::get_if<PolygonObstacle>(&o)) {
      if (point_in_polygon(point, p->points)) return true;
    }
  }
  return false;
}
}  // namespace

TEST_CASE("the shipped scenarios include the paper's two experiments", "[scenario][shipped]") {
  const auto files = shipped_scenarios();
  auto has = [&](const char* name) {
    return std::any_of(files.begin(), files.end(), [&](const fs::path& f) { return f.filename() == name; });
  };
  CHECK(has("paper_labyrinth.json"));
  CHECK(has("paper_s_bend_low_mu.json"));
  CHECK(files.size() >= 5);
}

TEST_CASE("every shipped scenario loads, starts free and keeps its target inside the walls",
          "[scenario][shipped]") {
  const Footprint footprint;  // RobuLab-10's outline (sim/geometry.hpp)
  for (const fs::path& file : shipped_scenarios()) {
    INFO(file.string());
    const ScenarioLoad load = load_scenario(file);
    INFO(fuzzynav::dsl::format(load.diagnostics));
    REQUIRE(load.scenario);
    CHECK(load.diagnostics.empty());
    const Scenario& s = *load.scenario;
    CHECK_FALSE(s.name.empty());
    CHECK_FALSE(s.description.empty());
    CHECK(fs::is_regular_file(s.rulebase));
    const World world(s);
    std::vector<Contact> contacts;
    world.contacts(s.start.pose(), footprint, contacts);
    CHECK(contacts.empty());
    // Free by a margin: not just touching a wall.
    CHECK(world.clearance({s.start.x, s.start.y, s.start.heading}, footprint, 1.0) > 0.05);
    CHECK(enclosed(world, s.start.pose().position()));
    CHECK(enclosed(world, s.target));
    CHECK_FALSE(inside_an_obstacle(s, s.target));
    // The goal disc is free of obstacles, so the robot can reach it.
    CHECK(world.clearance({s.target.x, s.target.y, 0.0}, Footprint{0.0, 0.0, 0.0}, 1.0) > s.goal_radius);
  }
}
