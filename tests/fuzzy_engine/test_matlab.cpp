// SPDX-License-Identifier: GPL-3.0-or-later
// Semantics::Matlab (a .fis model): evalfis of Octave's fuzzy-logic-toolkit 0.4.6, on small
// models computed by hand from the toolkit's documented algorithm (101 points including the
// range's ends, trapezoidal integration, exact comparisons, its quirks).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "fuzzy_engine/engine.hpp"

namespace fz = fuzzynav::fuzzy;

namespace {

// x in [0, 1]: LOW = trimf(-1, 0, 1), HIGH = trimf(0, 1, 2); y in [0, y_max].
fz::EngineModel fis(std::vector<fz::TermShape> output_terms, fz::DefuzzifierKind kind, double y_max = 100.0) {
  fz::EngineModel model;
  model.semantics = fz::Semantics::Matlab;
  fz::InputVariable x;
  x.name = "x";
  x.minimum = 0.0;
  x.maximum = 1.0;
  x.terms = {{"LOW", fz::Triangle{-1.0, 0.0, 1.0}}, {"HIGH", fz::Triangle{0.0, 1.0, 2.0}}};
  model.inputs.push_back(x);
  fz::OutputVariable y;
  y.name = "y";
  y.minimum = 0.0;
  y.maximum = y_max;
  for (std::size_t i = 0; i < output_terms.size(); ++i)
    y.terms.push_back({"T" + std::to_string(i), output_terms[i]});
  y.aggregation = fz::SNorm::Maximum;
  fz::Defuzzifier d;
  d.kind = kind;
  y.defuzzifier = d;
  model.outputs.push_back(y);
  fz::RuleBlock block;
  block.conjunction = fz::TNorm::Minimum;
  block.disjunction = fz::SNorm::Maximum;
  block.implication = fz::TNorm::Minimum;
  block.activation = fz::Activation{};
  model.rule_blocks.push_back(block);
  return model;
}

void add_rule(fz::EngineModel& model, std::int32_t in_term, std::int32_t out_term,
              std::vector<fz::Hedge> in_hedges = {}, std::vector<fz::Hedge> out_hedges = {},
              double weight = 1.0) {
  fz::Rule rule;
  rule.propositions.push_back({0, in_term, std::move(in_hedges)});
  rule.antecedent.push_back({fz::AntecedentNode::Kind::Proposition, 0});
  rule.consequents.push_back({0, out_term, std::move(out_hedges)});
  rule.weight = weight;
  model.rule_blocks[0].rules.push_back(rule);
}

double eval1(const fz::EngineModel& model, double x) {
  const fz::Engine engine = fz::compile(model);
  fz::Workspace workspace(engine);
  std::vector<double> out(1);
  const double in[] = {x};
  fz::evaluate(engine, in, workspace, out);
  return out[0];
}

// Over [0, 100] the 101 points are the integers 0..100, exactly: results below are exact
// up to the rounding of sums (1e-12).
constexpr double kMargin = 1e-12;

}  // namespace

TEST_CASE("Matlab centroid: trapezoidal integration over 101 points including the ends", "[matlab]") {
  // y = x / 100 on [0, 100] (trimf(0, 100, 200), HIGH at degree 1; the second rule does not
  // fire). With unit steps, trapz(x, v) = sum(v) - (v_0 + v_100) / 2: trapz(x, y) = 50.5 - 0.5
  // = 50 and, as sum_{i=0}^{100} i^2 = 338350, trapz(x, x y) = 3383.5 - 50 = 3333.5; the
  // centroid is 3333.5 / 50 = 66.67 (fuzzylite's midpoint sums give 66.665).
  fz::EngineModel model =
      fis({fz::Triangle{0.0, 100.0, 200.0}, fz::Triangle{0.0, 10.0, 20.0}}, fz::DefuzzifierKind::Centroid);
  add_rule(model, 1, 0);
  add_rule(model, 0, 1);
  CHECK(eval1(model, 1.0) == Approx(66.67).margin(kMargin));
  // Nothing fires (LOW and HIGH are both 0 outside [-1, 2]): 0/0.
  CHECK(std::isnan(eval1(model, 5.0)));
}

TEST_CASE("Matlab mom, som, lom: exact maxima over the points", "[matlab]") {
  const auto run = [](fz::DefuzzifierKind kind, double x) {
    fz::EngineModel model = fis({fz::Trapezoid{20.0, 40.0, 60.0, 80.0}, fz::Triangle{0.0, 10.0, 20.0}}, kind);
    add_rule(model, 1, 0);
    add_rule(model, 0, 1);
    return eval1(model, x);
  };
  CHECK(run(fz::DefuzzifierKind::SmallestOfMaximum, 1.0) == Approx(40.0).margin(kMargin));
  CHECK(run(fz::DefuzzifierKind::LargestOfMaximum, 1.0) == Approx(60.0).margin(kMargin));
  CHECK(run(fz::DefuzzifierKind::MeanOfMaximum, 1.0) == Approx(50.0).margin(kMargin));
  CHECK(run(fz::DefuzzifierKind::Centroid, 1.0) == Approx(50.0).margin(kMargin));
  // Nothing fires: every point is a maximum (0): the mean of all points, the range's ends.
  CHECK(run(fz::DefuzzifierKind::MeanOfMaximum, 5.0) == Approx(50.0).margin(kMargin));
  CHECK(run(fz::DefuzzifierKind::SmallestOfMaximum, 5.0) == 0.0);
  CHECK(run(fz::DefuzzifierKind::LargestOfMaximum, 5.0) == 100.0);
}

TEST_CASE("Matlab bisector: the toolkit returns the index of the point, not x", "[matlab]") {
  // A symmetric triangle peaking at x = 50, the 51st point: the toolkit's binary search
  // settles on index 51 (0.4.6 returns `midpoint`, an index, as crisp output).
  fz::EngineModel model =
      fis({fz::Triangle{0.0, 50.0, 100.0}, fz::Triangle{0.0, 10.0, 20.0}}, fz::DefuzzifierKind::Bisector);
  add_rule(model, 1, 0);
  add_rule(model, 0, 1);
  CHECK(eval1(model, 1.0) == 51.0);
}

TEST_CASE("Matlab: a one-rule FIS aggregates over the points (the toolkit's row-vector max)", "[matlab]") {
  // One rule: max over the row vector of its 101 values, so every point carries 1 and the
  // centroid is the range's middle, not the triangle's 20.
  fz::EngineModel model = fis({fz::Triangle{0.0, 20.0, 40.0}}, fz::DefuzzifierKind::Centroid);
  add_rule(model, 1, 0);
  CHECK(eval1(model, 1.0) == Approx(50.0).margin(kMargin));
}

TEST_CASE("Matlab hedges are powers, `extremely` is mu^3 (fuzzylite's is an S-curve)", "[matlab]") {
  // x = 0.5: HIGH = 0.5, so `extremely HIGH` = 0.125 clips T0 (1 everywhere) at 0.125. The
  // second rule (weight 0) keeps the FIS at two rules and never fires.
  fz::EngineModel model = fis({fz::Trapezoid{0.0, 0.0, 100.0, 100.0}, fz::Triangle{0.0, 10.0, 20.0}},
                              fz::DefuzzifierKind::MeanOfMaximum);
  add_rule(model, 1, 0, {fz::Hedge::Extremely});
  add_rule(model, 0, 1, {}, {}, 0.0);
  const fz::Engine engine = fz::compile(model);
  fz::Workspace workspace(engine);
  std::vector<double> out(1);
  fz::Trace trace;
  const double in[] = {0.5};
  fz::evaluate(engine, in, workspace, out, trace);
  CHECK(trace.rules[0].activation_degree == 0.125);
  CHECK(trace.rules[1].activation_degree == 0.0);
  CHECK_FALSE(trace.rules[1].fired);
  REQUIRE(trace.outputs[0].x.size() == 101);
  CHECK(trace.outputs[0].x[100] == 100.0);
  // trapmf(0, 0, 100, 100) = max(0, min(min(1, x/0), (100-x)/0)): 1 inside, min(1, NaN)
  // at the ends; clipped at 0.125 everywhere.
  CHECK(trace.outputs[0].membership[50] == 0.125);
}

TEST_CASE("Matlab Sugeno: singletons at equal locations merge, then the weighted average", "[matlab]") {
  // Rules at 0.7 (LOW, x = 0.3) and 0.3 (HIGH) both to constant 2, and HIGH to 8 at weight 0.5:
  // location 2 merges max(0.7, 0.3) = 0.7; location 8 has 0.15:
  // (0.7*2 + 0.15*8) / 0.85.
  fz::EngineModel model =
      fis({fz::Constant{2.0}, fz::Constant{8.0}}, fz::DefuzzifierKind::WeightedAverage, 10.0);
  add_rule(model, 0, 0);
  add_rule(model, 1, 0);
  add_rule(model, 1, 1, {}, {}, 0.5);
  CHECK(eval1(model, 0.3) == Approx((0.7 * 2 + 0.15 * 8) / 0.85).epsilon(1e-14));
  model.outputs[0].defuzzifier->kind = fz::DefuzzifierKind::WeightedSum;
  CHECK(eval1(model, 0.3) == Approx(0.7 * 2 + 0.15 * 8).epsilon(1e-14));
  // A consequent hedge raises the strength to 1/power: `very` at 0.7 -> sqrt(0.7).
  fz::EngineModel hedged =
      fis({fz::Constant{2.0}, fz::Constant{8.0}}, fz::DefuzzifierKind::WeightedSum, 10.0);
  add_rule(hedged, 0, 1, {}, {fz::Hedge::Very});
  add_rule(hedged, 1, 0, {}, {}, 0.0);
  CHECK(eval1(hedged, 0.3) == Approx(std::sqrt(0.7) * 8.0).epsilon(1e-14));
  // Nothing fires: wtaver is 0/0, wtsum 0.
  CHECK(eval1(hedged, 5.0) == 0.0);
  hedged.outputs[0].defuzzifier->kind = fz::DefuzzifierKind::WeightedAverage;
  CHECK(std::isnan(eval1(hedged, 5.0)));
}

TEST_CASE("Matlab: a linear output is the dot product with [inputs 1]", "[matlab]") {
  fz::EngineModel model =
      fis({fz::Linear{{4.0, 1.0}}, fz::Constant{0.0}}, fz::DefuzzifierKind::WeightedAverage, 10.0);
  add_rule(model, 1, 0);
  add_rule(model, 0, 1, {}, {}, 0.0);
  CHECK(eval1(model, 0.5) == Approx(3.0).epsilon(1e-14));
}

TEST_CASE("Matlab: what evalfis cannot mean is a compile error", "[matlab][compile]") {
  fz::EngineModel first = fis({fz::Triangle{0.0, 50.0, 100.0}}, fz::DefuzzifierKind::Centroid);
  add_rule(first, 1, 0);
  first.rule_blocks[0].activation = fz::Activation{fz::ActivationKind::First};
  CHECK_THROWS_AS(fz::compile(first), fz::CompileError);
  fz::EngineModel sugeno_triangle =
      fis({fz::Triangle{0.0, 5.0, 10.0}}, fz::DefuzzifierKind::WeightedAverage, 10.0);
  add_rule(sugeno_triangle, 1, 0);
  CHECK_THROWS_WITH(fz::compile(sugeno_triangle), Catch::Contains("constant and linear MFs only"));
}
