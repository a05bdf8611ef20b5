// SPDX-License-Identifier: GPL-3.0-or-later
// The open lists' heap (nav/detail/indexed_heap.hpp) against a sorted reference: after random
// pushes (new cells, keys lowered, raised or set to the same value), removals and pops, the heap
// pops exactly the reference's order (key, then cell), and contains() and key() agree with it.
#include <catch2/catch.hpp>

#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "nav/detail/indexed_heap.hpp"

using fuzzynav::nav::detail::IndexedHeap;

TEST_CASE("the indexed heap pops by key then cell after pushes, key changes and removals", "[heap]") {
  constexpr int kCells = 200;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> cell_of(0, kCells - 1);
  std::uniform_int_distribution<int> key_of(0, 40);  // few keys: many ties, decided by the cell
  std::uniform_int_distribution<int> action(0, 9);
  IndexedHeap<int> heap(kCells);
  std::map<std::int32_t, int> keys;              // cell -> key
  std::set<std::pair<int, std::int32_t>> order;  // (key, cell)
  long pops = 0;
  for (int step = 0; step < 20000; ++step) {
    const int a = action(rng);
    const std::int32_t cell = cell_of(rng);
    if (a < 5) {  // push or move (sometimes to the key it has)
      const auto it = keys.find(cell);
      const int key = (it != keys.end() && a == 0) ? it->second : key_of(rng);
      if (it != keys.end()) order.erase({it->second, cell});
      keys[cell] = key;
      order.insert({key, cell});
      heap.push(cell, key);
    } else if (a < 7) {
      const auto it = keys.find(cell);
      if (it != keys.end()) {
        order.erase({it->second, cell});
        keys.erase(it);
      }
      heap.remove(cell);
    } else if (!order.empty()) {
      const auto [key, expected] = *order.begin();
      REQUIRE(heap.top() == expected);
      REQUIRE(heap.top_key() == key);
      REQUIRE(heap.pop() == expected);
      order.erase(order.begin());
      keys.erase(expected);
      ++pops;
    }
    REQUIRE(heap.size() == order.size());
    REQUIRE(heap.contains(cell) == (keys.count(cell) == 1));
    if (keys.count(cell)) REQUIRE(heap.key(cell) == keys[cell]);
  }
  while (!order.empty()) {
    REQUIRE(heap.pop() == order.begin()->second);
    order.erase(order.begin());
  }
  CHECK(heap.empty());
  CHECK(pops > 1000);  // the pops were exercised, not only pushes
}
