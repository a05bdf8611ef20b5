// SPDX-License-Identifier: GPL-3.0-or-later
// The closed loop end to end (sim::run): the paper labyrinth from start to goal with the paper's
// navigator, per controller, integrator and fuzzy engine. The counter `real_time_factor` is the
// simulated time divided by the CPU time of the run (docs/performance.md, "Simulation").
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "fuzzy_engine/evaluator.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"
#include "sim/run.hpp"
#include "vehicle/params_json.hpp"

using namespace fuzzynav;

namespace {

struct Loaded {
  sim::Scenario scenario;
  vehicle::Params vehicle;
  fuzzy::EngineModel model;
  std::string fll;
  nav::Navigator navigation;
};

[[noreturn]] void fail(const std::string& message) {
  std::cerr << message << "\n";
  std::exit(1);
}

const Loaded& labyrinth() {
  static const Loaded loaded = [] {
    Loaded l;
    sim::ScenarioLoad load =
        sim::load_scenario(std::string(FUZZYNAV_SOURCE_DIR) + "/scenarios/paper_labyrinth.json");
    if (!load.scenario) fail(dsl::format(load.diagnostics));
    l.scenario = *load.scenario;
    const vehicle::ParamsLoad params = vehicle::load_params_file(l.scenario.vehicle);
    if (!params.ok()) fail(dsl::format(params.diagnostics));
    l.vehicle = *params.params;
    std::ifstream in(l.scenario.rulebase);
    std::stringstream text;
    text << in.rdbuf();
    l.fll = text.str();
    l.model = fuzzy::model_from_fuzzylite(*fuzzy::fuzzylite_from_fll(l.fll, l.scenario.rulebase));
    nav::NavigatorBind bound = nav::bind_navigator(nav::paper_navigator(), l.model, l.scenario.rulebase);
    if (!bound.navigator) fail(common::format(bound.diagnostics));
    l.navigation = std::move(*bound.navigator);
    return l;
  }();
  return loaded;
}

// range(0): 0 kinematic, 1 dynamic; range(1): 0 semi-implicit Euler, 1 RK4; range(2): 0 native,
// 1 fuzzylite.
void BM_PaperLabyrinth(benchmark::State& state) {
  const Loaded& l = labyrinth();
  sim::Scenario scenario = l.scenario;
  scenario.controller = state.range(0) == 0 ? sim::ControllerKind::Kinematic : sim::ControllerKind::Dynamic;
  scenario.timing.integrator =
      state.range(1) == 0 ? sim::IntegratorChoice::SemiImplicitEuler : sim::IntegratorChoice::Rk4;
  const std::unique_ptr<fuzzy::Evaluator> navigator =
      fuzzy::make_evaluator(state.range(2) == 0 ? "native" : "fuzzylite", l.model, l.fll);
  const sim::World world(scenario);
  sim::RunSetup setup{&scenario, &world, &l.vehicle, navigator.get(), &l.navigation};
  double simulated = 0.0, cpu = 0.0;
  bool reached = true;
  for (auto _ : state) {
    const sim::RunResult result = sim::run(setup);
    simulated += result.metrics.sim_time_s;
    cpu += result.metrics.cpu_time_s;
    reached = reached && result.metrics.reached_goal;
    benchmark::DoNotOptimize(result.metrics.path_length_m);
  }
  if (!reached) state.SkipWithError("the robot did not reach the goal");
  state.counters["sim_s_per_run"] = simulated / static_cast<double>(state.iterations());
  state.counters["real_time_factor"] = cpu > 0.0 ? simulated / cpu : 0.0;
  state.SetLabel(std::string(sim::name_of(scenario.controller)) + ", " +
                 std::string(sim::name_of(scenario.timing.integrator)) + ", " +
                 std::string(navigator->backend()));
}
BENCHMARK(BM_PaperLabyrinth)
    ->ArgsProduct({{0, 1}, {0, 1}, {0}})
    ->Args({1, 0, 1})
    ->Args({1, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
