// SPDX-License-Identifier: GPL-3.0-or-later
// evaluate_batch (and Evaluator::evaluate_rows, which `eval --csv` uses) against one
// evaluate() call per row: the same outputs to the last bit, lock-previous state carried from
// row to row, short output buffers, a foreign workspace.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "random_model.hpp"

namespace fz = fuzzynav::fuzzy;
using fuzzynav::test::Rng;

namespace {

// Bit-identical or both NaN: the batch runs the same code on the same workspace.
bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

TEST_CASE("evaluate_batch gives what one evaluate() per row gives", "[engine][batch]") {
  Rng rng(20261221);
  int compared = 0;
  for (int i = 0; i < 300; ++i) {
    fuzzynav::test::RandomEngineOptions options;
    options.chained = i % 3 == 1;
    options.functions = i % 3 == 2;
    const fz::EngineModel model = fuzzynav::test::random_engine(rng, options);
    INFO("engine #" << i);
    const fz::Engine engine = fz::compile(model);
    const std::size_t ni = engine.input_count(), no = engine.output_count();
    const std::size_t rows = 9;
    std::vector<double> inputs;
    for (std::size_t r = 0; r < rows; ++r) {
      const std::vector<double> x = fuzzynav::test::random_inputs(rng, model);
      inputs.insert(inputs.end(), x.begin(), x.end());
    }
    fz::Workspace single(engine), batched(engine);
    std::vector<double> expected(rows * no), got(rows * no, 12345.0);
    for (std::size_t r = 0; r < rows; ++r)
      fz::evaluate(engine, std::span<const double>(inputs).subspan(r * ni, ni), single,
                   std::span<double>(expected).subspan(r * no, no));
    REQUIRE(fz::evaluate_batch(engine, inputs, batched, got) == (ni > 0 ? rows : (no > 0 ? rows : 0)));
    for (std::size_t k = 0; k < rows * no; ++k) {
      ++compared;
      if (!same(expected[k], got[k]))
        FAIL("row " << k / no << " output " << k % no << ": " << expected[k] << " vs " << got[k]);
    }
    // The evaluator's rows (eval --csv) are the same, from a fresh evaluator.
    auto evaluator = fz::make_evaluator("native", model);
    std::vector<double> rows_out(rows * no, 12345.0);
    evaluator->evaluate_rows(inputs, rows_out);
    for (std::size_t k = 0; k < rows * no; ++k) CHECK(same(expected[k], rows_out[k]));
  }
  CHECK(compared > 1000);
}

TEST_CASE("evaluate_batch: lock-previous carries over, short buffers, foreign workspace", "[engine][batch]") {
  Rng rng(7);
  fz::EngineModel model = fuzzynav::test::random_engine(rng);
  for (auto& out : model.outputs) out.lock_previous = true;
  const fz::Engine engine = fz::compile(model);
  const std::size_t ni = engine.input_count(), no = engine.output_count();
  REQUIRE(ni > 0);
  REQUIRE(no > 0);
  std::vector<double> inputs;
  for (int r = 0; r < 5; ++r) {
    const std::vector<double> x = fuzzynav::test::random_inputs(rng, model);
    inputs.insert(inputs.end(), x.begin(), x.end());
  }
  // Rows 2 and 3 have NaN inputs: where no rule fires, lock-previous repeats an earlier output.
  for (std::size_t i = 0; i < ni; ++i)
    inputs[2 * ni + i] = inputs[3 * ni + i] = std::numeric_limits<double>::quiet_NaN();
  fz::Workspace single(engine), batched(engine);
  std::vector<double> expected(5 * no), got(5 * no);
  for (std::size_t r = 0; r < 5; ++r)
    fz::evaluate(engine, std::span<const double>(inputs).subspan(r * ni, ni), single,
                 std::span<double>(expected).subspan(r * no, no));
  fz::evaluate_batch(engine, inputs, batched, got);
  for (std::size_t k = 0; k < 5 * no; ++k) CHECK(same(expected[k], got[k]));

  // Room for two rows of outputs: two rows are evaluated, the rest of the inputs ignored.
  fz::Workspace fresh(engine);
  std::vector<double> two(2 * no + 1, 99.0);
  CHECK(fz::evaluate_batch(engine, inputs, fresh, two) == 2);
  for (std::size_t k = 0; k < 2 * no; ++k) CHECK(same(expected[k], two[k]));
  CHECK(two[2 * no] == 99.0);

  // A workspace of another engine: NaN outputs, nothing evaluated.
  const fz::Engine other = fz::compile(fuzzynav::test::random_engine(rng));
  fz::Workspace foreign(other);
  std::vector<double> nan_out(5 * no, 0.0);
  fz::evaluate_batch(engine, inputs, foreign, nan_out);
  for (double v : nan_out) CHECK(std::isnan(v));
}

// evaluate() sums the activations of weighted outputs as the rules fire (no activation lists);
// a trace goes through the lists (it reports them). Both must give the same bits, including
// lock-previous state carried over from one evaluation to the next.
TEST_CASE("evaluate with and without a trace: the same outputs", "[engine][batch]") {
  Rng rng(2026122107);
  int compared = 0;
  for (int i = 0; i < 300; ++i) {
    fuzzynav::test::RandomEngineOptions options;
    options.chained = i % 3 == 1;
    options.functions = i % 3 == 2;
    fz::EngineModel model = fuzzynav::test::random_engine(rng, options);
    if (i % 2 == 0)
      for (auto& out : model.outputs) out.lock_previous = true;
    INFO("engine #" << i);
    const fz::Engine engine = fz::compile(model);
    const std::size_t no = engine.output_count();
    fz::Workspace plain(engine), traced(engine);
    std::vector<double> expected(no), got(no, 12345.0);
    for (int r = 0; r < 6; ++r) {
      std::vector<double> x = fuzzynav::test::random_inputs(rng, model);
      if (r == 3)
        for (double& v : x) v = std::numeric_limits<double>::quiet_NaN();
      fz::evaluate(engine, x, plain, expected);
      fz::Trace trace;
      fz::evaluate(engine, x, traced, got, trace);
      for (std::size_t o = 0; o < no; ++o) {
        ++compared;
        if (!same(expected[o], got[o]))
          FAIL("evaluation " << r << " output " << o << ": " << expected[o] << " vs " << got[o]);
        CHECK(same(trace.outputs[o].value, expected[o]));
      }
    }
  }
  CHECK(compared > 1000);
}
