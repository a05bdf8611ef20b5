// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the scenario reader (sim::parse_scenario), then what `fuzzynav run` does with a
// scenario it accepted: write it back (--dump-scenario, scenario.json), build the world (ray
// casts, contacts, ground zones) and run the closed loop for a few hundred physics steps.
//
// Invariants: the written scenario reads back and writes the same text again; a run never
// gives a non-finite metric or trace value unless it ended as "diverged".
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "dsl/rulebase.hpp"
#include "fuzz/fuzz_support.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "sim/run.hpp"
#include "sim/run_output.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"
#include "vehicle/params.hpp"

#ifndef FUZZYNAV_SOURCE_DIR
#error "FUZZYNAV_SOURCE_DIR must name the source tree (for rulebases/rodic_mester.fll)"
#endif

namespace {

using namespace fuzzynav;

// The paper's navigator, loaded once: every accepted scenario is run with it.
struct Navigator {
  fuzzy::EngineModel model;
  std::unique_ptr<fuzzy::Evaluator> evaluator;
  nav::Navigator navigation;
};

const Navigator& navigator() {
  static const Navigator instance = [] {
    const std::string path = std::string(FUZZYNAV_SOURCE_DIR) + "/rulebases/rodic_mester.fll";
    dsl::LoadResult loaded = dsl::load_rulebase(path);
    if (!loaded.model) {
      std::fputs(dsl::format(loaded.diagnostics).c_str(), stderr);
      std::abort();
    }
    Navigator n;
    n.model = *loaded.model;
    n.evaluator = fuzzy::make_evaluator("native", n.model);
    n.navigation = *nav::bind_navigator(nav::paper_navigator(), n.model, path).navigator;
    return n;
  }();
  return instance;
}

constexpr const char* kFile = "fuzz.json";
constexpr const char* kBase = "/fuzz-base";  // relative paths in the scenario resolve here

void check_finite(double value, const sim::Metrics& metrics, const char* what) {
  if (metrics.end_reason == sim::EndReason::Diverged) return;
  FUZZ_CHECK_MSG(std::isfinite(value), std::string(what) + " is not finite in a run that did not diverge");
}

void exercise_world_and_run(sim::Scenario scenario) {
  const sim::World world(scenario);
  const vehicle::Params params = vehicle::table_a1();
  const sim::Footprint footprint = sim::footprint_of(params);
  const sim::Pose2 start = scenario.start.pose();
  for (int k = 0; k < 8; ++k) {
    const double angle = start.heading + k * 0.7853981633974483;
    (void)world.cast_ray({start.x, start.y}, {std::cos(angle), std::sin(angle)}, scenario.sensors.range);
  }
  std::vector<sim::Contact> contacts;
  world.contacts(start, footprint, contacts);
  for (const sim::Contact& c : contacts) FUZZ_CHECK(std::isfinite(c.depth) && c.depth >= 0.0);
  (void)world.clearance(start, footprint, scenario.sensors.range);
  (void)world.ground_at({start.x, start.y});

  // A short run: at most 300 physics steps (the fuzzer's budget is 1 s per input).
  scenario.timing.time_limit = std::min(scenario.timing.time_limit, 300 * scenario.timing.physics_step);
  vehicle::Params run_params = params;
  run_params.time_step = scenario.timing.physics_step;
  const Navigator& nav = navigator();
  sim::RunSetup setup;
  setup.scenario = &scenario;
  setup.world = &world;
  setup.vehicle = &run_params;
  setup.navigator = nav.evaluator.get();
  setup.navigation = &nav.navigation;
  sim::RunResult result;
  try {
    result = sim::run(setup);
  } catch (const std::invalid_argument&) {
    return;  // a set-up the loop refuses (e.g. a period that is no whole number of steps)
  }
  const sim::Metrics& m = result.metrics;
  if (m.end_reason == sim::EndReason::Diverged) FUZZ_CHECK(!m.diverged_variable.empty());
  check_finite(m.path_length_m, m, "path_length_m");
  check_finite(m.energy_j, m, "energy_j");
  check_finite(m.max_speed_mps, m, "max_speed_mps");
  check_finite(m.rms_jerk, m, "rms_jerk");
  for (const sim::TraceRow& row : result.trace) {
    check_finite(row.x, m, "trace x");
    check_finite(row.y, m, "trace y");
    check_finite(row.speed, m, "trace speed");
    check_finite(row.omega_right, m, "trace omega_right");
  }
  (void)sim::metrics_json(m);
  (void)sim::trace_csv(result);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = fuzz::as_text(data, size);
  const sim::ScenarioLoad loaded = sim::parse_scenario(text, kFile, kBase);
  fuzz::check_diagnostics(loaded.diagnostics, kFile, text, loaded.scenario.has_value());
  for (const dsl::Diagnostic& d : loaded.diagnostics)
    FUZZ_CHECK_MSG(!d.json_path.empty() || d.line > 0, dsl::format(d));
  if (!loaded.scenario) return 0;

  // --dump-scenario's text reads back, and writing that gives the same text.
  const std::string written = sim::to_json_text(*loaded.scenario, kBase);
  const sim::ScenarioLoad again = sim::parse_scenario(written, "again.json", kBase);
  FUZZ_CHECK_MSG(again.scenario.has_value(), written + "\n" + dsl::format(again.diagnostics));
  FUZZ_CHECK_MSG(sim::to_json_text(*again.scenario, kBase) == written, written);

  exercise_world_and_run(*loaded.scenario);
  return 0;
}
