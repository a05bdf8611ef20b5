// SPDX-License-Identifier: GPL-3.0-or-later
// The data objective allocates nothing per row: the allocations of one evaluation (engines'
// workspaces, per-chunk sums) do not grow with the number of rows. Its own executable: it
// replaces the global operator new to count allocations.
#include <catch2/catch.hpp>

#include "../allocation_counter.hpp"
#include "common.hpp"
#include "fuzzy_engine/engine.hpp"
#include "tune/data.hpp"

using namespace fuzzynav;
using fuzzynav::test::allocations_during;

TEST_CASE("the counter sees allocations (the test can fail)", "[allocations]") {
  CHECK(allocations_during([] { delete new int(3); }) == 1);
}

TEST_CASE("a data evaluation allocates nothing per row", "[allocations]") {
  const fuzzy::EngineModel model = test::load_model("rulebases/rodic_mester.fll");
  const fuzzy::Engine engine = fuzzy::compile(model);
  tune::Pool pool(1);
  // Whole chunks, so the per-chunk bookkeeping is the only thing that grows (by 10x the rows).
  const tune::DataSet small = test::make_data(model, tune::kChunkRows, 1);
  const tune::DataSet large = test::make_data(model, 10 * tune::kChunkRows, 1);
  const tune::DataObjective small_objective(small, model), large_objective(large, model);
  small_objective.evaluate(engine, pool);  // warm up (thread-local buffers, first-use allocations)
  large_objective.evaluate(engine, pool);
  const long a = allocations_during([&] { small_objective.evaluate(engine, pool); });
  const long b = allocations_during([&] { large_objective.evaluate(engine, pool); });
  INFO("allocations: " << a << " for " << small.rows << " rows, " << b << " for " << large.rows);
  CHECK(b == a);
  CHECK(a < 40);  // a workspace, the sums, the result: a handful, not one per row
}
