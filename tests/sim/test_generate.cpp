// SPDX-License-Identifier: GPL-3.0-or-later
// The benchmark generators: valid, solvable, deterministic worlds, and the structure each
// generator promises (a perfect maze is a spanning tree, rooms keep the start and target clear).
#include <catch2/catch.hpp>

#include <cmath>
#include <nlohmann/json.hpp>

#include "sim/generate_world.hpp"
#include "sim/grid_path.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

using namespace fuzzynav::sim;

namespace {

GeneratedWorld make(GeneratorKind kind, std::uint64_t seed,
                    std::vector<std::pair<std::string, double>> settings = {}) {
  GeneratorRequest request;
  request.kind = kind;
  request.seed = seed;
  request.settings = std::move(settings);
  return generate_world(request);
}

// Distance from a point to the nearest wall or obstacle, from the simulation's own World (a
// footprint of 1 mm around the point).
double distance_to_world(const World& world, Vec2 point) {
  const Footprint dot{0.001, 0.001, 0.001};
  return world.clearance({point.x, point.y, 0.0}, dot, 5.0);
}

double interior_wall_length(const Scenario& s) {
  double total = 0.0;
  for (std::size_t i = 1; i < s.walls.size(); ++i)  // walls[0] is the outline
    for (std::size_t p = 0; p + 1 < s.walls[i].points.size(); ++p)
      total += length(s.walls[i].points[p + 1] - s.walls[i].points[p]);
  return total;
}

double obstacle_area(const Scenario& s) {
  double area = 0.0;
  for (const Obstacle& o : s.obstacles)
    if (const auto* r = std::get_if<RectangleObstacle>(&o)) area += r->size.x * r->size.y;
  return area;
}

}  // namespace

TEST_CASE("generate: every kind gives worlds that load, start clear and have a wide route", "[generate]") {
  const Footprint footprint;  // RobuLab-10, the default of a request
  for (const auto& [name, kind] : generator_names())
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      INFO(name << " seed " << seed);
      const GeneratedWorld world = make(kind, seed);
      const std::string text = to_json_text(world.scenario);
      const ScenarioLoad load = parse_scenario(text, "generated.json");
      CHECK(load.diagnostics.empty());
      REQUIRE(load.scenario);
      CHECK(to_json_text(*load.scenario) == text);

      const World simulated(*load.scenario);
      CHECK(simulated.clearance(load.scenario->start.pose(), footprint, 1.0) >= 0.05);
      CHECK(world_check_failure(*load.scenario, footprint, 1.2) == std::nullopt);

      // The optimal path, checked against the World (not the grid that made it): every point on
      // it keeps the footprint's bounding radius from everything, less a grid cell (the path
      // joins cell centres; 0.05 m).
      REQUIRE(world.optimal_path.size() >= 2);
      CHECK(world.optimal_path.front() == load.scenario->start.pose().position());
      CHECK(world.optimal_path.back() == load.scenario->target);
      double path_length = 0.0;
      for (std::size_t i = 0; i + 1 < world.optimal_path.size(); ++i) {
        const Vec2 a = world.optimal_path[i], b = world.optimal_path[i + 1];
        path_length += length(b - a);
        for (int k = 0; k <= 20; ++k)
          CHECK(distance_to_world(simulated, a + (k / 20.0) * (b - a)) >= footprint.bounding_radius() - 0.05);
      }
      // Stored to the millimetre, to the goal disc: 0.3 m short of the target.
      CHECK(world.optimal_path_length_m == Approx(path_length - 0.3).margin(0.002));
      CHECK(stored_optimal_path_length(*load.scenario) == world.optimal_path_length_m);
      const double straight = length(load.scenario->target - load.scenario->start.pose().position()) - 0.3;
      CHECK(world.optimal_path_length_m >= straight - 1e-3);
      CHECK(load.scenario->timing.time_limit >= 30.0);
    }
}

TEST_CASE("generate: a seed gives the same world, byte for byte, another seed another world", "[generate]") {
  for (const auto& [name, kind] : generator_names()) {
    INFO(name);
    const std::string first = to_json_text(make(kind, 42).scenario);
    CHECK(to_json_text(make(kind, 42).scenario) == first);
    CHECK(to_json_text(make(kind, 43).scenario) != first);
  }
}

TEST_CASE("generate: a perfect maze is a spanning tree of its cells, braiding removes walls",
          "[generate][maze]") {
  for (const auto& [rows, cols] : {std::pair{3, 5}, std::pair{6, 6}, std::pair{1, 7}}) {
    const double w = 1.5;
    const GeneratedWorld perfect =
        make(GeneratorKind::Maze, 7, {{"rows", rows}, {"cols", cols}, {"corridor_width", w}});
    // rows (cols - 1) + (rows - 1) cols interior edges; a spanning tree of rows x cols cells opens
    // rows x cols - 1 of them.
    const int interior_edges = rows * (cols - 1) + (rows - 1) * cols;
    const int walls_left = interior_edges - (rows * cols - 1);
    CHECK(interior_wall_length(perfect.scenario) == Approx(walls_left * w).margin(1e-9));
    const GeneratedWorld braided =
        make(GeneratorKind::Maze, 7, {{"rows", rows}, {"cols", cols}, {"corridor_width", w}, {"braid", 1.0}});
    if (rows > 1)
      CHECK(interior_wall_length(braided.scenario) < interior_wall_length(perfect.scenario) - 0.5 * w);
  }
  // A single row is a straight corridor: the optimal path is the straight line between the end
  // cells' centres, less the goal radius.
  const GeneratedWorld corridor =
      make(GeneratorKind::Maze, 1, {{"rows", 1}, {"cols", 4}, {"corridor_width", 1.6}});
  CHECK(corridor.optimal_path_length_m == Approx(3 * 1.6 - 0.3).margin(1e-9));
  CHECK(corridor.scenario.start.heading == 0.0);  // facing east, along the corridor
}

TEST_CASE("generate: barn fields fill with the fill fraction, impossible fields are refused",
          "[generate][barn]") {
  const GeneratedWorld empty = make(GeneratorKind::Barn, 3, {{"fill", 0.0}});
  CHECK(empty.scenario.obstacles.empty());
  CHECK(empty.optimal_path_length_m ==
        Approx(length(empty.scenario.target - empty.scenario.start.pose().position()) - 0.3).margin(1e-9));
  double sparse = 0.0, dense = 0.0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    sparse += obstacle_area(make(GeneratorKind::Barn, seed, {{"fill", 0.40}}).scenario);
    dense += obstacle_area(make(GeneratorKind::Barn, seed, {{"fill", 0.50}}).scenario);
  }
  CHECK(dense > 1.5 * sparse);
  // Every cell of the 24 x 24 field filled: no route, whatever the seed.
  CHECK_THROWS_AS(make(GeneratorKind::Barn, 1, {{"fill", 0.95}, {"smooth", 0}, {"rows", 6}, {"cols", 6}}),
                  GeneratorError);
  CHECK_THROWS_AS(make(GeneratorKind::Barn, 1, {{"margin", 1.0}}), GeneratorError);  // smaller than min_gap
}

TEST_CASE("generate: room obstacles keep clear of the start and the target", "[generate][room]") {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const GeneratedWorld room = make(GeneratorKind::Room, seed, {{"count", 6}, {"keep_clear", 1.2}});
    const Scenario& s = room.scenario;
    CHECK(s.obstacles.size() == 6);
    const Vec2 start = s.start.pose().position();
    // The robot faces the target (heading rounded to a milliradian).
    CHECK(std::abs(wrap_angle(s.start.heading - std::atan2(s.target.y - start.y, s.target.x - start.x))) <
          1e-3);
    // Inside the room: every obstacle's bounding box within the walls (10 m x 8 m by default).
    const World obstacles_only({}, s.obstacles);  // the room's walls are 1 m from both
    const Bounds box = obstacles_only.bounds();
    CHECK(box.min.x >= -1e-9);
    CHECK(box.min.y >= -1e-9);
    CHECK(box.max.x <= 10.0 + 1e-9);
    CHECK(box.max.y <= 8.0 + 1e-9);
    CHECK(distance_to_world(obstacles_only, start) >= 1.2 - 1e-3);
    CHECK(distance_to_world(obstacles_only, s.target) >= 1.2 - 1e-3);
  }
}

TEST_CASE("generate: bad settings are refused with the setting's name", "[generate]") {
  CHECK(setting_error(GeneratorKind::Maze, "rows", 5) == std::nullopt);
  CHECK(setting_error(GeneratorKind::Maze, "rows", 2.5)->find("a whole number") != std::string::npos);
  CHECK(setting_error(GeneratorKind::Maze, "rows", 0)->find("\"rows\"") != std::string::npos);
  CHECK(setting_error(GeneratorKind::Barn, "corridor_width", 1.5)->find("no setting \"corridor_width\"") !=
        std::string::npos);
  CHECK(setting_error(GeneratorKind::Room, "count", std::nan(""))->find("\"count\"") != std::string::npos);
  CHECK_THROWS_WITH(make(GeneratorKind::Maze, 1, {{"corridor_width", 1.0}}),
                    Catch::Contains("corridor_width (1 m) must be at least min_gap"));
  CHECK_THROWS_WITH(make(GeneratorKind::Room, 1, {{"min_size", 2.0}, {"max_size", 1.0}}),
                    Catch::Contains("min_size"));
  // 60 x 60 cells of 10 m: 600 m square, 144 million grid cells at 5 cm.
  CHECK_THROWS_WITH(make(GeneratorKind::Maze, 1, {{"rows", 60}, {"cols", 60}, {"corridor_width", 10}}),
                    Catch::Contains("too large for a grid of 0.05 m cells"));
}

TEST_CASE("generate: a scenario without a stored optimal path gets one computed", "[generate]") {
  Scenario s;
  s.walls.push_back({{{0, 0}, {12, 0}, {12, 2}, {0, 2}}, true});
  s.start = {1.0, 1.0, 0.0};
  s.target = {11.0, 1.0};
  CHECK_FALSE(stored_optimal_path_length(s));
  const auto path = optimal_path(s, Footprint{});
  REQUIRE(path);
  CHECK(path->length_m == Approx(10.0 - 0.3).margin(1e-9));
}
