// SPDX-License-Identifier: GPL-3.0-or-later
// The data objective: DATA.csv read against a rulebase (golden diagnostics), the normalised RMSE
// with its NaN rules, the same bits at any thread count, and history.jsonl's reader.
// To regenerate the golden files after an intended change of wording:
// FUZZYNAV_UPDATE_GOLDEN=1 test_tune "[golden]", then review the diff.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common.hpp"
#include "dsl/rulebase.hpp"
#include "fuzzy_engine/engine.hpp"
#include "tune/data.hpp"
#include "tune/history.hpp"

using namespace fuzzynav;

namespace {

const fuzzy::EngineModel& paper() {
  static const fuzzy::EngineModel model = test::load_model("rulebases/rodic_mester.fll");
  return model;
}

void check_golden(const std::string& directory, const std::string& file, const std::string& text) {
  const std::string expect = test::source_path("tests/tune/data/" + directory + "/" +
                                               std::filesystem::path(file).stem().string() + ".expect");
  if (std::getenv("FUZZYNAV_UPDATE_GOLDEN")) std::ofstream(expect, std::ios::binary) << text;
  REQUIRE(std::filesystem::exists(expect));
  INFO("diagnostics of " << file << ":\n" << text);
  CHECK(text == test::read_text(expect));
}

std::string diagnose_data(const std::string& file) {
  const std::string text = test::read_text(test::source_path("tests/tune/data/errors/" + file));
  const tune::DataLoad load = tune::parse_data(text, file, paper());
  return common::format(load.diagnostics) + (load.data ? "(data)\n" : "(no data)\n");
}

}  // namespace

#define GOLDEN_DATA(file, what) \
  TEST_CASE("DATA.csv: " what, "[tune][data][golden]") { check_golden("errors", file, diagnose_data(file)); }

GOLDEN_DATA("no_target.csv", "a header without a target column")
GOLDEN_DATA("missing_input.csv", "an input without a column")
GOLDEN_DATA("not_a_number.csv", "a cell that is not a number, at its line and column")
GOLDEN_DATA("short_row.csv", "a row shorter than the header")
GOLDEN_DATA("duplicate_column.csv", "a column named twice")
GOLDEN_DATA("no_header.csv", "no header row")
GOLDEN_DATA("nan_input.csv", "an input that is not finite")
GOLDEN_DATA("no_target_value.csv", "every target empty or nan")
GOLDEN_DATA("misspelt_target.csv", "a misspelt target column: a warning with a suggestion, then no target")
GOLDEN_DATA("empty.csv", "an empty file")
GOLDEN_DATA("infinite_target.csv", "an infinite target")
GOLDEN_DATA("ignored_column.csv", "a blank line, an extra column (a warning), an empty target")

TEST_CASE("DATA.csv: columns in any order, extra columns ignored, empty targets skipped", "[tune][data]") {
  const std::string text =
      "speed,motion,course,proximityFwd,proximityBck,proximityRgt,proximityLft,time\n"
      "1.25,1,0,3,3,3,3,0.0\n"
      ",1,0.3,3,3,3,3,0.1\n";
  const tune::DataLoad load = tune::parse_data(text, "d.csv", paper());
  REQUIRE(load.data);
  const tune::DataSet& d = *load.data;
  CHECK(d.rows == 2);
  CHECK(d.target_output == std::vector<std::size_t>{0});  // speed
  CHECK(d.target_cells == 1);
  CHECK(d.inputs[0 * 6 + 5] == 1.0);  // motion, in model order
  CHECK(d.inputs[1 * 6 + 0] == 0.3);  // course of row 2
  CHECK(std::isnan(d.targets[1]));
}

TEST_CASE("the cost is 0 on the rulebase's own outputs and grows with a perturbation", "[tune][data]") {
  const tune::DataSet data = test::make_data(paper(), 700, 1);
  const tune::DataObjective objective(data, paper());
  tune::Pool pool(2);
  const fuzzy::Engine same = fuzzy::compile(paper());
  const tune::DataCost zero = objective.evaluate(same, pool);
  CHECK(zero.rmse == 0.0);
  fuzzy::EngineModel moved = paper();
  std::get<fuzzy::Gaussian>(moved.outputs[0].terms[4].shape).mean += 0.2;  // speed.HIGH
  const tune::DataCost cost = objective.evaluate(fuzzy::compile(moved), pool);
  CHECK(cost.rmse > 1e-3);
  CHECK(cost.output_rmse[0] > 0);
  CHECK(cost.output_rmse[1] == 0.0);  // yawrate does not depend on speed's terms
  // Pooled over both outputs' cells: sqrt((e0^2 + e1^2) / 2) with e1 = 0.
  CHECK(cost.rmse == Approx(cost.output_rmse[0] / std::sqrt(2.0)).epsilon(1e-12));
}

TEST_CASE("the cost: NaN targets skipped, a NaN output where a target exists counts as a full range",
          "[tune][data]") {
  // A rulebase that gives NaN where no rule fires (x beyond the triangle, default nan).
  const dsl::LoadResult loaded = dsl::parse_rulebase(
      "Engine: t\nInputVariable: x\n  range: 0 1\n  term: LOW Triangle 0 0.2 0.4\n"
      "OutputVariable: y\n  range: 0 2\n  default: nan\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n"
      "  term: A Triangle 0 1 2\nRuleBlock: b\n  implication: Minimum\n  activation: General\n"
      "  rule: if x is LOW then y is A\n",
      dsl::Format::Fll, "t.fll");
  REQUIRE(loaded.model);
  const fuzzy::EngineModel& m = *loaded.model;
  const fuzzy::Engine engine = fuzzy::compile(m);
  fuzzy::Workspace w(engine);
  double y_low = 0.0, y_far = 0.0;
  fuzzy::evaluate(engine, std::vector<double>{0.2}, w, std::span(&y_low, 1));
  fuzzy::evaluate(engine, std::vector<double>{0.9}, w, std::span(&y_far, 1));
  REQUIRE(std::isfinite(y_low));
  REQUIRE(std::isnan(y_far));
  tune::DataSet d;
  d.rows = 3;
  d.input_count = 1;
  d.inputs = {0.9, 0.2, 0.2};
  d.target_output = {0};
  // Row 1: a target where the rulebase gives NaN (a full range); row 2: no target (skipped);
  // row 3: met exactly.
  d.targets = {0.5, std::nan(""), y_low};
  d.target_cells = 2;
  const tune::DataObjective objective(d, m);
  tune::Pool pool(1);
  const tune::DataCost c = objective.evaluate(engine, pool);
  CHECK(c.rmse == Approx(std::sqrt(0.5)).epsilon(1e-15));  // sqrt((1^2 + 0^2) / 2)
  CHECK(c.output_rmse[0] == c.rmse);
}

TEST_CASE("the cost has the same bits at any thread count and batch size", "[tune][data]") {
  const tune::DataSet data = test::make_data(paper(), 3000, 2);
  fuzzy::EngineModel a = paper(), b = paper();
  std::get<fuzzy::Gaussian>(a.outputs[0].terms[2].shape).standard_deviation = 0.25;
  std::get<fuzzy::Gaussian>(b.outputs[1].terms[0].shape).mean = -1.1;
  const fuzzy::Engine ea = fuzzy::compile(a), eb = fuzzy::compile(b);
  const tune::DataObjective objective(data, paper());
  tune::Pool one(1), three(3);
  const double a1 = objective.evaluate(ea, one).rmse;
  CHECK(objective.evaluate(ea, three).rmse == a1);
  const fuzzy::Engine* both[] = {&ea, &eb};
  const std::vector<tune::DataCost> batch = objective.evaluate(both, three);
  CHECK(batch[0].rmse == a1);
  CHECK(batch[1].rmse == objective.evaluate(eb, one).rmse);
  CHECK(batch[1].rmse != a1);
}

// ---------------------------------------------------------------------------------------------
// history.jsonl

#define GOLDEN_HISTORY(file, what)                                                                \
  TEST_CASE("history.jsonl: " what, "[tune][history][golden]") {                                  \
    const std::string text = test::read_text(test::source_path("tests/tune/data/history/" file)); \
    const tune::HistoryFile h = tune::parse_history(text, file);                                  \
    check_golden("history", file,                                                                 \
                 common::format(h.diagnostics) + std::to_string(h.entries.size()) + " entries" +  \
                     (h.truncated_tail ? ", a truncated last line\n" : "\n"));                    \
  }

GOLDEN_HISTORY("gap.jsonl", "an evaluation out of order")
GOLDEN_HISTORY("bad_parameter.jsonl", "a parameter that is not a number, at its column")
GOLDEN_HISTORY("unknown_key.jsonl", "an unknown key")
GOLDEN_HISTORY("broken_line.jsonl", "a line that is not JSON (not the last: not a kill's truncation)")
GOLDEN_HISTORY("missing_objectives.jsonl", "a line without objectives")
GOLDEN_HISTORY("truncated_tail.jsonl", "a truncated last line is ignored, a null objective read as NaN")

TEST_CASE("history lines read back as written, bit for bit", "[tune][history]") {
  tune::HistoryEntry e;
  e.evaluation = 0;
  e.inputs = "0123456789abcdef";
  e.parameters = {{"speed.HIGH.mean", 1.3000000000000003}, {"x.A.vertex_b", -0.1}};
  e.objectives = {{"trip_time_s", 25.640799999999995}, {"rms_jerk", std::nan("")}};
  e.metrics = {{"success", 0.475}};
  const std::string line = tune::history_line(e);
  const tune::HistoryFile h = tune::parse_history(line + "\n", "h.jsonl");
  REQUIRE(h.diagnostics.empty());
  REQUIRE(h.entries.size() == 1);
  const tune::HistoryEntry& r = h.entries[0];
  CHECK(r.parameters == e.parameters);
  CHECK(r.objectives[0] == e.objectives[0]);
  CHECK(std::isnan(r.objectives[1].second));
  CHECK(r.metrics == e.metrics);
  CHECK(tune::history_line(r) == line);
}
