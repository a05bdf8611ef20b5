// SPDX-License-Identifier: GPL-3.0-or-later
// The compiled engine on small hand-made models whose results are computed by hand:
// defuzzifiers, weighted (Takagi-Sugeno) outputs, defaults, lock-previous, lock-range,
// consequent hedges, activation methods, compile errors, threads and the trace.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "fuzzy_engine/engine.hpp"

namespace fz = fuzzynav::fuzzy;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// x in [0, 1] with terms LOW = Ramp(1, 0), HIGH = Ramp(0, 1) (degree x); y in [0, 10].
fz::EngineModel base_model(std::vector<fz::TermShape> output_terms, fz::Defuzzifier defuzzifier) {
  fz::EngineModel model;
  fz::InputVariable x;
  x.name = "x";
  x.minimum = 0.0;
  x.maximum = 1.0;
  x.terms = {{"LOW", fz::Ramp{1.0, 0.0}}, {"HIGH", fz::Ramp{0.0, 1.0}}};
  model.inputs.push_back(x);
  fz::OutputVariable y;
  y.name = "y";
  y.minimum = 0.0;
  y.maximum = 10.0;
  for (std::size_t i = 0; i < output_terms.size(); ++i)
    y.terms.push_back({"T" + std::to_string(i), output_terms[i]});
  y.aggregation = fz::SNorm::Maximum;
  y.defuzzifier = defuzzifier;
  y.default_value = kNaN;
  model.outputs.push_back(y);
  fz::RuleBlock block;
  block.conjunction = fz::TNorm::Minimum;
  block.disjunction = fz::SNorm::Maximum;
  block.implication = fz::TNorm::Minimum;
  model.rule_blocks.push_back(block);
  return model;
}

// `if x is <term> then y is <hedges> T<out>` with a weight.
void add_rule(fz::EngineModel& model, std::int32_t in_term, std::int32_t out_term, double weight = 1.0,
              std::vector<fz::Hedge> out_hedges = {}) {
  fz::Rule rule;
  rule.propositions.push_back({0, in_term, {}});
  rule.antecedent.push_back({fz::AntecedentNode::Kind::Proposition, 0});
  rule.consequents.push_back({0, out_term, std::move(out_hedges)});
  rule.weight = weight;
  model.rule_blocks[0].rules.push_back(rule);
}

double eval1(const fz::Engine& engine, fz::Workspace& workspace, double x) {
  std::vector<double> out(engine.output_count());
  const double in[] = {x};
  fz::evaluate(engine, in, workspace, out);
  return out[0];
}

double eval1(const fz::EngineModel& model, double x) {
  const fz::Engine engine = fz::compile(model);
  fz::Workspace workspace(engine);
  return eval1(engine, workspace, x);
}

fz::Defuzzifier integral(fz::DefuzzifierKind kind, int resolution = 100) {
  fz::Defuzzifier d;
  d.kind = kind;
  d.resolution = resolution;
  return d;
}

}  // namespace

TEST_CASE("integral defuzzifiers of a symmetric triangle give its center", "[engine][defuzzifier]") {
  // The whole triangle (degree 1 at x = 1): samples at 0.05, 0.15, ..., 9.95.
  for (auto kind :
       {fz::DefuzzifierKind::Centroid, fz::DefuzzifierKind::Bisector, fz::DefuzzifierKind::MeanOfMaximum}) {
    fz::EngineModel model = base_model({fz::Triangle{0.0, 5.0, 10.0}}, integral(kind));
    add_rule(model, 1, 0);
    // Symmetric samples around 5: the exact results are 5 up to rounding of the sums (1e-12).
    CHECK(eval1(model, 1.0) == Approx(5.0).margin(1e-12));
  }
  // The peak 5 falls between samples 4.95 and 5.05 (equal degrees): smallest and largest of them.
  fz::EngineModel som =
      base_model({fz::Triangle{0.0, 5.0, 10.0}}, integral(fz::DefuzzifierKind::SmallestOfMaximum));
  add_rule(som, 1, 0);
  CHECK(eval1(som, 1.0) == Approx(4.95).margin(1e-12));
  fz::EngineModel lom =
      base_model({fz::Triangle{0.0, 5.0, 10.0}}, integral(fz::DefuzzifierKind::LargestOfMaximum));
  add_rule(lom, 1, 0);
  CHECK(eval1(lom, 1.0) == Approx(5.05).margin(1e-12));
}

TEST_CASE("maximum defuzzifiers of a clipped triangle find the plateau's ends", "[engine][defuzzifier]") {
  // Clipped at 0.5 (x = 0.5): degree 0.5 on [2.5, 7.5]; the first sample inside is 2.55, the
  // last 7.45 (sample 2.45 has degree 0.49).
  const auto run = [](fz::DefuzzifierKind kind) {
    fz::EngineModel model = base_model({fz::Triangle{0.0, 5.0, 10.0}}, integral(kind));
    add_rule(model, 1, 0);
    return eval1(model, 0.5);
  };
  CHECK(run(fz::DefuzzifierKind::SmallestOfMaximum) == Approx(2.55).margin(1e-12));
  CHECK(run(fz::DefuzzifierKind::LargestOfMaximum) == Approx(7.45).margin(1e-12));
  CHECK(run(fz::DefuzzifierKind::MeanOfMaximum) == Approx(5.0).margin(1e-12));
  CHECK(run(fz::DefuzzifierKind::Centroid) == Approx(5.0).margin(1e-12));
}

TEST_CASE("centroid and bisector of a ramp, against the closed forms over the samples",
          "[engine][defuzzifier]") {
  // Membership x/10 sampled at x_i = (i + 1/2) h, h = 0.1, N = 100:
  // sum x_i = h N^2 / 2 = 500, sum x_i^2 = h^2 (N^3/3 - N/12) = 3333.25, centroid 6.6665.
  fz::EngineModel model = base_model({fz::Ramp{0.0, 10.0}}, integral(fz::DefuzzifierKind::Centroid));
  add_rule(model, 1, 0);
  CHECK(eval1(model, 1.0) == Approx(3333.25 / 500.0).epsilon(1e-12));
  // The continuous bisector splits the triangle's area at sqrt(50); the sampled algorithm
  // lands within one sample spacing (0.1) of it.
  fz::EngineModel bisector = base_model({fz::Ramp{0.0, 10.0}}, integral(fz::DefuzzifierKind::Bisector));
  add_rule(bisector, 1, 0);
  CHECK(eval1(bisector, 1.0) == Approx(std::sqrt(50.0)).margin(0.1));
}

TEST_CASE("weighted average and weighted sum of constant terms", "[engine][defuzzifier]") {
  // Rules at degrees 0.6 (x LOW at x = 0.4) and 0.4 (x HIGH) to constants 2 and 8:
  // average (0.6*2 + 0.4*8) / 1 = 4.4, sum 4.4 too; with weight 0.5 on the second rule,
  // average (1.2 + 1.6) / 0.8 = 3.5, sum 2.8.
  fz::Defuzzifier average;
  average.kind = fz::DefuzzifierKind::WeightedAverage;
  fz::EngineModel model = base_model({fz::Constant{2.0}, fz::Constant{8.0}}, average);
  add_rule(model, 0, 0);
  add_rule(model, 1, 1, 0.5);
  CHECK(eval1(model, 0.4) == Approx(3.5).epsilon(1e-14));
  model.outputs[0].defuzzifier->kind = fz::DefuzzifierKind::WeightedSum;
  CHECK(eval1(model, 0.4) == Approx(2.8).epsilon(1e-14));
}

TEST_CASE("Takagi-Sugeno with a linear term reads the (clamped) inputs", "[engine][defuzzifier]") {
  fz::Defuzzifier average;
  average.kind = fz::DefuzzifierKind::WeightedAverage;
  fz::EngineModel model = base_model({fz::Linear{{4.0, 1.0}}}, average);  // 4 x + 1
  add_rule(model, 1, 0);
  CHECK(eval1(model, 0.5) == Approx(3.0).epsilon(1e-14));
  model.inputs[0].lock_range = true;  // x = 2 is clamped to 1 before the term reads it
  CHECK(eval1(model, 2.0) == Approx(5.0).epsilon(1e-14));
}

TEST_CASE("no rule fires: the default, NaN default, lock-previous, reset", "[engine][state]") {
  fz::EngineModel model = base_model({fz::Triangle{0.0, 5.0, 10.0}}, integral(fz::DefuzzifierKind::Centroid));
  add_rule(model, 1, 0);  // fires for x > 1e-6 only (degree x)
  CHECK(std::isnan(eval1(model, 0.0)));
  model.outputs[0].default_value = 7.0;
  CHECK(eval1(model, 0.0) == 7.0);
  // A degree within fuzzylite's 1e-6 of 0 does not fire either.
  CHECK(eval1(model, 5e-7) == 7.0);

  model.outputs[0].lock_previous = true;
  const fz::Engine engine = fz::compile(model);
  fz::Workspace workspace(engine);
  CHECK(eval1(engine, workspace, 0.0) == 7.0);  // nothing previous yet: the default
  const double fired = eval1(engine, workspace, 1.0);
  CHECK(fired == Approx(5.0).margin(1e-12));
  CHECK(eval1(engine, workspace, 0.0) == fired);  // keeps the previous value
  CHECK(eval1(engine, workspace, 0.0) == fired);
  workspace.reset();
  CHECK(eval1(engine, workspace, 0.0) == 7.0);
}

TEST_CASE("lock-range clamps inputs before fuzzification and outputs after defuzzification",
          "[engine][state]") {
  fz::EngineModel model = base_model({fz::Triangle{0.0, 5.0, 10.0}}, integral(fz::DefuzzifierKind::Centroid));
  add_rule(model, 1, 0);
  model.outputs[0].default_value = 20.0;
  CHECK(eval1(model, 0.0) == 20.0);
  model.outputs[0].lock_range = true;
  CHECK(eval1(model, 0.0) == 10.0);
  // HIGH = Ramp(0, 1) is 1 above 1 anyway; LOW = Ramp(1, 0) is 0 below 0 unless clamped.
  fz::EngineModel low = base_model({fz::Triangle{0.0, 5.0, 10.0}}, integral(fz::DefuzzifierKind::Centroid));
  add_rule(low, 0, 0);
  CHECK(std::isnan(eval1(low, 2.0)));  // LOW(2) = 0: nothing fires
  low.inputs[0].lock_range = true;
  CHECK(eval1(low, -3.0) == Approx(5.0).margin(1e-12));  // clamped to 0: LOW = 1
}

TEST_CASE("consequent hedges modify the activation degree, carried over to later consequents",
          "[engine][hedges]") {
  // if x is HIGH then y is not T0 and y is T1, at degree 0.1: T0 at 0.9, and T1 at 0.9 too
  // (fuzzylite applies consequent hedges to one running degree).
  fz::Defuzzifier average;
  average.kind = fz::DefuzzifierKind::WeightedAverage;
  fz::EngineModel model = base_model({fz::Constant{2.0}, fz::Constant{8.0}}, average);
  fz::Rule rule;
  rule.propositions.push_back({0, 1, {}});
  rule.antecedent.push_back({fz::AntecedentNode::Kind::Proposition, 0});
  rule.consequents.push_back({0, 0, {fz::Hedge::Not}});
  rule.consequents.push_back({0, 1, {}});
  model.rule_blocks[0].rules.push_back(rule);
  const fz::Engine engine = fz::compile(model);
  fz::Workspace workspace(engine);
  std::vector<double> out(1);
  fz::Trace trace;
  const double in[] = {0.1};
  fz::evaluate(engine, in, workspace, out, trace);
  REQUIRE(trace.outputs[0].activated.size() == 2);
  CHECK(trace.outputs[0].activated[0].degree == Approx(0.9).epsilon(1e-15));
  CHECK(trace.outputs[0].activated[1].degree == Approx(0.9).epsilon(1e-15));
  CHECK(out[0] == Approx(5.0).epsilon(1e-14));
  CHECK(trace.rules.size() == 1);
  CHECK(trace.rules[0].fired);
  CHECK(trace.rules[0].activation_degree == Approx(0.1).epsilon(1e-15));
}

TEST_CASE("activation methods choose the rules fuzzylite's documentation says", "[engine][activation]") {
  // Three rules to constants 1, 2, 3 at degrees LOW = 0.7, HIGH = 0.3, HIGH*0.5 = 0.15 (x = 0.3).
  fz::Defuzzifier sum;
  sum.kind = fz::DefuzzifierKind::WeightedSum;
  fz::EngineModel model = base_model({fz::Constant{1.0}, fz::Constant{2.0}, fz::Constant{3.0}}, sum);
  add_rule(model, 0, 0);
  add_rule(model, 1, 1);
  add_rule(model, 1, 2, 0.5);
  const auto run = [&](fz::Activation activation) {
    model.rule_blocks[0].activation = activation;
    return eval1(model, 0.3);
  };
  const double all = 0.7 * 1 + 0.3 * 2 + 0.15 * 3;
  CHECK(run({fz::ActivationKind::General}) == Approx(all));
  CHECK(run({fz::ActivationKind::First, 1}) == Approx(0.7));
  CHECK(run({fz::ActivationKind::First, 2, 0.5}) == Approx(0.7));  // only degrees >= 0.5 count
  CHECK(run({fz::ActivationKind::Last, 1}) == Approx(0.45));
  CHECK(run({fz::ActivationKind::Highest, 2}) == Approx(0.7 + 0.6));
  CHECK(run({fz::ActivationKind::Lowest, 1}) == Approx(0.45));
  CHECK(run({fz::ActivationKind::Proportional}) == Approx(all / 1.15));
  CHECK(run({fz::ActivationKind::Threshold, 1, 0.3, fz::Comparison::GreaterThanOrEqualTo}) ==
        Approx(0.7 + 0.6));
  CHECK(run({fz::ActivationKind::Threshold, 1, 0.3, fz::Comparison::LessThan}) == Approx(0.45));
}

TEST_CASE("compile errors name what is wrong", "[engine][compile]") {
  const auto error_of = [](const fz::EngineModel& model) -> std::string {
    try {
      (void)fz::compile(model);
    } catch (const fz::CompileError& e) {
      return e.what();
    }
    return "";
  };
  fz::EngineModel good = base_model({fz::Triangle{0.0, 5.0, 10.0}}, integral(fz::DefuzzifierKind::Centroid));
  add_rule(good, 1, 0);
  CHECK(error_of(good).empty());

  fz::EngineModel bad_term = good;
  bad_term.rule_blocks[0].rules[0].propositions[0].term = 5;
  CHECK_THAT(error_of(bad_term), Catch::Contains("term #5 of input variable 'x'"));
  fz::EngineModel bad_variable = good;
  bad_variable.rule_blocks[0].rules[0].consequents[0].variable = 3;
  CHECK_THAT(error_of(bad_variable), Catch::Contains("output variable #3"));
  fz::EngineModel zero_resolution = good;
  zero_resolution.outputs[0].defuzzifier->resolution = 0;
  CHECK_THAT(error_of(zero_resolution), Catch::Contains("resolution"));
  fz::EngineModel huge_resolution = good;
  huge_resolution.outputs[0].defuzzifier->resolution = 2'000'000'000;
  CHECK_THAT(error_of(huge_resolution), Catch::Contains("resolution"));
  fz::EngineModel no_implication = good;
  no_implication.rule_blocks[0].implication.reset();
  CHECK_THAT(error_of(no_implication), Catch::Contains("no implication"));
  fz::EngineModel no_defuzzifier = good;
  no_defuzzifier.outputs[0].defuzzifier.reset();
  CHECK_THAT(error_of(no_defuzzifier), Catch::Contains("no defuzzifier"));
  fz::EngineModel no_aggregation = good;
  no_aggregation.outputs[0].aggregation.reset();
  CHECK(error_of(no_aggregation).empty());  // one consequent: fuzzylite needs no aggregation
  add_rule(no_aggregation, 0, 0);
  CHECK_THAT(error_of(no_aggregation), Catch::Contains("no aggregation"));
  fz::EngineModel infinite_weight = good;
  infinite_weight.rule_blocks[0].rules[0].weight = std::numeric_limits<double>::infinity();
  CHECK_THAT(error_of(infinite_weight), Catch::Contains("weight"));
  fz::EngineModel unsorted = good;
  unsorted.inputs[0].terms.push_back({"D", fz::Discrete{{{1.0, 0.0}, {0.0, 1.0}}}});
  CHECK_THAT(error_of(unsorted), Catch::Contains("sorted"));
  fz::EngineModel dangling_and = good;
  dangling_and.rule_blocks[0].rules[0].antecedent.push_back({fz::AntecedentNode::Kind::And, 0});
  CHECK_THAT(error_of(dangling_and), Catch::Contains("malformed"));
  fz::EngineModel no_conjunction = good;
  {
    fz::Rule& rule = no_conjunction.rule_blocks[0].rules[0];
    rule.propositions.push_back({0, 0, {}});
    rule.antecedent.push_back({fz::AntecedentNode::Kind::Proposition, 1});
    rule.antecedent.push_back({fz::AntecedentNode::Kind::And, 0});
  }
  CHECK(error_of(no_conjunction).empty());
  no_conjunction.rule_blocks[0].conjunction.reset();
  CHECK_THAT(error_of(no_conjunction), Catch::Contains("no conjunction"));
}

TEST_CASE("inputs: NaN and infinities, missing values, a foreign workspace", "[engine]") {
  fz::EngineModel model = base_model({fz::Triangle{0.0, 5.0, 10.0}}, integral(fz::DefuzzifierKind::Centroid));
  add_rule(model, 1, 0);
  model.outputs[0].default_value = 3.0;
  const fz::Engine engine = fz::compile(model);
  fz::Workspace workspace(engine);
  CHECK(eval1(engine, workspace, kNaN) == 3.0);  // NaN degree: the rule does not fire
  CHECK(eval1(engine, workspace, std::numeric_limits<double>::infinity()) == Approx(5.0).margin(1e-12));
  std::vector<double> out(1, 0.0);
  fz::evaluate(engine, std::span<const double>{}, workspace, out);  // no inputs at all: NaN input
  CHECK(out[0] == 3.0);
  const fz::Engine other = fz::compile(model);
  fz::Workspace foreign(other);
  const double in[] = {1.0};
  fz::evaluate(engine, in, foreign, out);
  CHECK(std::isnan(out[0]));
}

TEST_CASE("one engine serves several threads, each with its own workspace", "[engine][threads]") {
  fz::EngineModel model = base_model({fz::Triangle{0.0, 2.0, 6.0}, fz::Gaussian{7.0, 1.0}},
                                     integral(fz::DefuzzifierKind::Centroid));
  add_rule(model, 0, 0);
  add_rule(model, 1, 1);
  const fz::Engine engine = fz::compile(model);
  std::vector<double> expected(1000);
  {
    fz::Workspace workspace(engine);
    for (std::size_t i = 0; i < expected.size(); ++i)
      expected[i] = eval1(engine, workspace, static_cast<double>(i) / 1000.0);
  }
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      fz::Workspace workspace(engine);
      for (int repeat = 0; repeat < 20; ++repeat)
        for (std::size_t i = 0; i < expected.size(); ++i)
          if (eval1(engine, workspace, static_cast<double>(i) / 1000.0) != expected[i]) ++mismatches[t];
    });
  for (auto& thread : threads) thread.join();
  for (int m : mismatches) CHECK(m == 0);
}

TEST_CASE("the trace reports degrees, rule activations and the aggregated set", "[engine][trace]") {
  fz::EngineModel model =
      base_model({fz::Triangle{0.0, 5.0, 10.0}}, integral(fz::DefuzzifierKind::Centroid, 10));
  add_rule(model, 0, 0);
  add_rule(model, 1, 0);
  const fz::Engine engine = fz::compile(model);
  fz::Workspace workspace(engine);
  std::vector<double> out(1);
  fz::Trace trace;
  const double in[] = {0.25};
  fz::evaluate(engine, in, workspace, out, trace);
  REQUIRE(trace.input_degrees.size() == 1);
  CHECK(trace.input_degrees[0] == std::vector<double>{0.75, 0.25});
  REQUIRE(trace.rules.size() == 2);
  CHECK(trace.rules[0].activation_degree == 0.75);
  CHECK(trace.rules[1].activation_degree == 0.25);
  REQUIRE(trace.outputs[0].x.size() == 10);
  CHECK(trace.outputs[0].x[0] == 0.5);
  CHECK(trace.outputs[0].membership[0] == Approx(0.1));   // min(0.75, 0.5/5)
  CHECK(trace.outputs[0].membership[5] == Approx(0.75));  // x = 5.5: min(0.75, 0.9)
  CHECK(trace.outputs[0].defuzzified);
  CHECK(trace.outputs[0].value == out[0]);
}
