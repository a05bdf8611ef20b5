// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the DATA.csv reader of `fuzzynav tune --data` (tune::parse_data) with the paper's
// rulebase, and what tune does next with an accepted data set: the cost of the rulebase on it
// (finite, and 0 <= cost; each row a sample).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dsl/rulebase.hpp"
#include "fuzz/fuzz_support.hpp"
#include "fuzzy_engine/engine.hpp"
#include "tune/data.hpp"

#ifndef FUZZYNAV_SOURCE_DIR
#error "FUZZYNAV_SOURCE_DIR must name the source tree (for rulebases/rodic_mester.fll)"
#endif

namespace {

const fuzzynav::fuzzy::EngineModel& model() {
  static const fuzzynav::fuzzy::EngineModel m = [] {
    const auto loaded =
        fuzzynav::dsl::load_rulebase(std::string(FUZZYNAV_SOURCE_DIR) + "/rulebases/rodic_mester.fll");
    if (!loaded.model) std::abort();
    return *loaded.model;
  }();
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fuzzynav;
  const std::string_view text = fuzz::as_text(data, size);
  const tune::DataLoad load = tune::parse_data(text, "fuzz.csv", model());
  fuzz::check_diagnostics(load.diagnostics, "fuzz.csv", text, load.data.has_value());
  if (!load.data) return 0;
  const tune::DataSet& d = *load.data;
  FUZZ_CHECK(d.inputs.size() == d.rows * d.input_count);
  FUZZ_CHECK(d.targets.size() == d.rows * d.target_output.size());
  FUZZ_CHECK(d.target_cells > 0);
  for (double x : d.inputs) FUZZ_CHECK(std::isfinite(x));
  static const fuzzy::Engine engine = fuzzy::compile(model());
  static tune::Pool pool(1);
  const tune::DataObjective objective(d, model());
  const tune::DataCost cost = objective.evaluate(engine, pool);
  FUZZ_CHECK(std::isfinite(cost.rmse) && cost.rmse >= 0);
  return 0;
}
