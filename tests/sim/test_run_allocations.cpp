// The step loop allocates nothing: this executable replaces the global operator new and counts
// the allocations made inside Simulation::run() (its own executable, so the replacement
// disturbs no other test).
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "run_fixture.hpp"
#include "sim/run.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};

void* counted_allocation(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

template <typename Work>
long allocations_during(Work&& work) {
  g_allocations = 0;
  g_counting = true;
  work();
  g_counting = false;
  return g_allocations.load();
}
}  // namespace

void* operator new(std::size_t size) { return counted_allocation(size); }
void* operator new[](std::size_t size) { return counted_allocation(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_allocation(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace fuzzynav;

TEST_CASE("the counter sees allocations (the test can fail)", "[allocations]") {
  CHECK(allocations_during([] { delete new int(3); }) == 1);
}

TEST_CASE("the step loop allocates nothing (native engine, both controllers)", "[allocations]") {
  for (const auto controller : {sim::ControllerKind::Kinematic, sim::ControllerKind::Dynamic}) {
    for (const char* file : {"paper_labyrinth.json", "friction_patch.json"}) {
      auto loaded = test::load_run(test::shipped_scenario(file));
      loaded.scenario.controller = controller;
      loaded.scenario.sensors.noise_sigma = 0.01;  // the noise paths too
      loaded.scenario.localisation.heading_sigma = 0.01;
      sim::RunOptions options;
      options.regions = sim::regions_from_metadata(loaded.scenario);
      sim::Simulation simulation(loaded.setup(), options);
      const sim::RunResult* result = nullptr;
      INFO(file << " with the " << sim::name_of(controller) << " controller");
      CHECK(allocations_during([&] { result = &simulation.run(); }) == 0);
      CHECK(result->metrics.sim_time_s > 5.0);  // it really ran
    }
  }
  // A run with a collision (impacts, collision events) allocates nothing either.
  auto loaded = test::load_run(test::sim_data("wall_ahead.json"));
  sim::Simulation simulation(loaded.setup());
  const sim::RunResult* result = nullptr;
  CHECK(allocations_during([&] { result = &simulation.run(); }) == 0);
  CHECK(result->metrics.collisions >= 1);
}
