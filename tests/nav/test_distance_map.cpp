// SPDX-License-Identifier: GPL-3.0-or-later
// The incremental distance transform (nav/distance_map.hpp) against brute force: after every
// batch of obstacles added and removed, every cell's squared distance to its nearest obstacle
// cell (capped) is the exact one, and changed() lists exactly the cells whose distance changed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include "nav/distance_map.hpp"

using fuzzynav::nav::DistanceMap;

namespace {

std::vector<std::int32_t> brute_force(const std::vector<bool>& obstacle, int width, int height,
                                      int max_distance) {
  std::vector<std::int32_t> out(obstacle.size(), DistanceMap::kFar);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      std::int32_t best = DistanceMap::kFar;
      for (int oy = std::max(0, y - max_distance); oy <= std::min(height - 1, y + max_distance); ++oy)
        for (int ox = std::max(0, x - max_distance); ox <= std::min(width - 1, x + max_distance); ++ox)
          if (obstacle[oy * width + ox]) {
            const std::int32_t d = (ox - x) * (ox - x) + (oy - y) * (oy - y);
            if (d <= max_distance * max_distance) best = std::min(best, d);
          }
      out[y * width + x] = best;
    }
  return out;
}

}  // namespace

TEST_CASE("the distance map equals brute force after obstacles come and go", "[distance_map]") {
  constexpr int kWidth = 47, kHeight = 31, kMax = 6;
  DistanceMap map(kWidth, kHeight, kMax);
  std::vector<bool> obstacle(kWidth * kHeight, false);
  std::mt19937 random(7);
  std::vector<std::int32_t> before(obstacle.size(), DistanceMap::kFar);
  int mismatches = 0, batches = 0;
  for (int batch = 0; batch < 60; ++batch, ++batches) {
    // Mostly additions early, mostly removals late; wall-like runs and single cells.
    const bool add = batch < 30 ? random() % 4 != 0 : random() % 3 == 0;
    for (int k = 0; k < 12; ++k) {
      int x = static_cast<int>(random() % kWidth), y = static_cast<int>(random() % kHeight);
      const int run = static_cast<int>(random() % 5);
      for (int r = 0; r <= run && x < kWidth; ++r, ++x) {
        const std::int32_t cell = y * kWidth + x;
        if (add && !obstacle[cell]) {
          obstacle[cell] = true;
          map.set_obstacle(cell);
        } else if (!add && obstacle[cell]) {
          obstacle[cell] = false;
          map.remove_obstacle(cell);
        }
      }
    }
    map.update();
    const std::vector<std::int32_t> expected = brute_force(obstacle, kWidth, kHeight, kMax);
    std::set<std::int32_t> changed_expected;
    for (std::size_t c = 0; c < expected.size(); ++c) {
      if (map.squared_distance(static_cast<std::int32_t>(c)) != expected[c]) ++mismatches;
      if (expected[c] != before[c]) changed_expected.insert(static_cast<std::int32_t>(c));
    }
    const std::set<std::int32_t> changed(map.changed().begin(), map.changed().end());
    CHECK(changed.size() == map.changed().size());  // each cell once
    CHECK(changed == changed_expected);
    before = expected;
  }
  CHECK(batches == 60);
  CHECK(mismatches == 0);
}

TEST_CASE("distances are in cells, far beyond the maximum", "[distance_map]") {
  DistanceMap map(20, 20, 5);
  map.set_obstacle(10 * 20 + 10);
  map.update();
  CHECK(map.distance(10 * 20 + 10) == 0.0);
  CHECK(map.distance(10 * 20 + 13) == 3.0);
  CHECK(map.distance(14 * 20 + 13) == 5.0);                        // 3-4-5
  CHECK(map.squared_distance(10 * 20 + 16) == DistanceMap::kFar);  // 6 > 5
  CHECK(std::isinf(map.distance(0)));
  map.remove_obstacle(10 * 20 + 10);
  map.update();
  CHECK(std::isinf(map.distance(10 * 20 + 13)));
  CHECK(map.changed().size() > 60);  // every cell within 5 of it went back to far
}
