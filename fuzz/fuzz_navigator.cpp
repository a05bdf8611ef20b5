// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the navigator file reader (nav::parse_navigator, scenarios/navigators/*.json), and
// what a run does next with an accepted navigator: write it back (which must read again to the
// same text), bind it to the paper's rulebase, and, when it binds and its map stays small, run a
// NavigatorState for a few steps on made-up observations (every command must be finite).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dsl/rulebase.hpp"
#include "fuzz/fuzz_support.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "nav/navigator.hpp"
#include "nav/state.hpp"

#ifndef FUZZYNAV_SOURCE_DIR
#error "FUZZYNAV_SOURCE_DIR must name the source tree (for rulebases/rodic_mester.fll)"
#endif

namespace {

using namespace fuzzynav;

const fuzzy::EngineModel& paper_model() {
  static const fuzzy::EngineModel model = [] {
    dsl::LoadResult loaded =
        dsl::load_rulebase(std::string(FUZZYNAV_SOURCE_DIR) + "/rulebases/rodic_mester.fll");
    FUZZ_CHECK(loaded.model.has_value());
    return *loaded.model;
  }();
  return model;
}

void exercise(const nav::Navigator& navigator) {
  nav::RunContext context;
  context.start = {0.0, 0.0, 0.0};
  context.target = {4.0, 1.0};
  const nav::MapSpec& map = navigator.spec.map;
  if (map.enabled) {
    // Keep the fuzzer's 1 s per input: no map beyond 250 000 cells.
    const double side = 2.0 * map.margin + 4.0;
    if (side * side / (map.resolution * map.resolution) > 250000.0) return;
  }
  std::unique_ptr<nav::NavigatorState> state;
  try {
    state = std::make_unique<nav::NavigatorState>(navigator, fuzzy::make_evaluator("native", paper_model()),
                                                  context);
  } catch (const std::invalid_argument&) {
    return;  // e.g. a sector whose nothing_seen the scenario's range exceeds
  }
  std::vector<double> sectors(state->sectors().size(), 1.0);
  std::vector<nav::RayReading> scan;
  if (const nav::ScannerSpec* s = state->scanner())
    for (int i = 0; i < std::min(s->rays, 720); ++i) scan.push_back({0.01 * i, 1.5, i % 3 == 0});
  for (int step = 0; step < 5; ++step) {
    nav::Observation o;
    o.time = 0.05 * step;
    o.pose = {0.1 * step, 0.0, 0.2 * step};
    o.forward_speed = 0.5;
    o.sectors = sectors;
    o.scan = scan;
    const nav::Command c = state->step(o);
    FUZZ_CHECK(std::isfinite(c.speed) && std::isfinite(c.yaw_rate));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = fuzz::as_text(data, size);
  const nav::NavigatorLoad loaded = nav::parse_navigator(text, "fuzz.json", "/fuzz-base");
  fuzz::check_diagnostics(loaded.diagnostics, "fuzz.json", text, loaded.ok());
  if (!loaded.ok()) return 0;
  const std::string written = nav::to_json_text(*loaded.spec);
  const nav::NavigatorLoad again = nav::parse_navigator(written, "written.json", "/fuzz-base");
  FUZZ_CHECK_MSG(again.ok(), written);
  FUZZ_CHECK_MSG(nav::to_json_text(*again.spec) == written, written);
  const nav::NavigatorBind bound = nav::bind_navigator(*loaded.spec, paper_model(), "rodic_mester.fll");
  fuzz::check_diagnostics(bound.diagnostics, "fuzz.json", text, bound.navigator.has_value());
  if (bound.navigator) exercise(*bound.navigator);
  return 0;
}
