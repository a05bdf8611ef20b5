// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "fuzzy_engine/coverage.hpp"

using namespace fuzzynav::fuzzy;

namespace {

// The exact part's options: threshold, budget and resolution, the rest default.
ExactCoverageOptions exact_options(double threshold, std::size_t budget, double min_width_fraction) {
  ExactCoverageOptions options;
  options.threshold = threshold;
  options.box_budget = budget;
  options.min_width_fraction = min_width_fraction;
  return options;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

InputVariable input(std::string name, double lo, double hi, std::vector<Term> terms) {
  InputVariable v;
  v.name = std::move(name);
  v.minimum = lo;
  v.maximum = hi;
  v.lock_range = true;
  v.terms = std::move(terms);
  return v;
}

OutputVariable output(std::string name, double lo, double hi, std::vector<Term> terms) {
  OutputVariable v;
  v.name = std::move(name);
  v.minimum = lo;
  v.maximum = hi;
  v.terms = std::move(terms);
  v.aggregation = SNorm::Maximum;
  v.defuzzifier = Defuzzifier{};
  return v;
}

Proposition is(int variable, int term, std::vector<Hedge> hedges = {}) {
  return {variable, term, std::move(hedges)};
}

// A conjunction of `antecedent` (postfix: p0 p1 and p2 and ...) with `consequents`.
Rule rule(std::vector<Proposition> antecedent, std::vector<Proposition> consequents, double weight = 1.0) {
  Rule r;
  r.propositions = std::move(antecedent);
  for (std::size_t k = 0; k < r.propositions.size(); ++k) {
    r.antecedent.push_back({AntecedentNode::Kind::Proposition, static_cast<std::int32_t>(k)});
    if (k > 0) r.antecedent.push_back({AntecedentNode::Kind::And, 0});
  }
  r.consequents = std::move(consequents);
  r.weight = weight;
  return r;
}

EngineModel with_rules(std::vector<InputVariable> inputs, std::vector<OutputVariable> outputs,
                       std::vector<Rule> rules) {
  EngineModel m;
  m.inputs = std::move(inputs);
  m.outputs = std::move(outputs);
  RuleBlock block;
  block.conjunction = TNorm::Minimum;
  block.disjunction = SNorm::Maximum;
  block.implication = TNorm::Minimum;
  block.rules = std::move(rules);
  m.rule_blocks.push_back(std::move(block));
  return m;
}

// One input x in [0, 10] with LOW (1 at 0, 0 at 4) and HIGH (0 at 6, 1 at 10): at threshold
// 0.1 LOW covers x <= 3.6 and HIGH x >= 6.4, so (3.6, 6.4) is uncovered: 28 % of the range.
EngineModel gap_model() {
  return with_rules({input("x", 0, 10, {{"LOW", Triangle{0, 0, 4}}, {"HIGH", Triangle{6, 10, 10}}})},
                    {output("y", 0, 1, {{"A", Triangle{0, 0.25, 0.5}}, {"B", Triangle{0.5, 0.75, 1}}})},
                    {rule({is(0, 0)}, {is(0, 0)}), rule({is(0, 1)}, {is(0, 1)})});
}

}  // namespace

TEST_CASE("the exact part brackets a known gap", "[coverage]") {
  const EngineModel m = gap_model();
  const ExactCoverage exact = exact_coverage(m, exact_options(0.1, 100'000, 1.0 / 1024));
  CHECK_FALSE(exact.proven);
  CHECK_FALSE(exact.budget_exhausted);
  // Proven-uncovered boxes lie inside the gap; with the undecided ones they cover all of it.
  for (const Box& b : exact.uncovered) {
    CHECK(b.ranges[0].lo >= 3.6 - 1e-9);
    CHECK(b.ranges[0].hi <= 6.4 + 1e-9);
  }
  CHECK(exact.uncovered_fraction <= 0.28 + 1e-9);
  CHECK(exact.uncovered_fraction + exact.undecided_fraction >= 0.28 - 1e-9);
  // At a resolution of 10/1024 only the two boxes at the gap's ends stay undecided.
  CHECK(exact.undecided_fraction <= 2.0 / 1024 + 1e-12);
  CHECK(exact.uncovered.size() == 1);  // merged into one box
  CHECK_FALSE(exact.proven_covered(std::vector<double>{5.0}));
  CHECK(exact.proven_covered(std::vector<double>{1.0}));
  CHECK(exact.proven_covered(std::vector<double>{9.0}));
}

TEST_CASE("the sampled part measures the gap and agrees with the exact part", "[coverage]") {
  CoverageOptions options;
  options.samples = 100'000;
  const CoverageReport r = analyze_coverage(gap_model(), options);
  // A 1-D additive recurrence has discrepancy O(log N / N): 1e-3 is a generous bound at N = 1e5.
  CHECK(r.sampled_fraction == Approx(0.28).margin(1e-3));
  CHECK(r.inconsistent_samples == 0);
  REQUIRE_FALSE(r.worst.empty());
  // The weakest points are in the gap's core (4, 6), where both rules fire at 0.
  CHECK(r.worst.front().inputs[0] > 4.0);
  CHECK(r.worst.front().inputs[0] < 6.0);
  CHECK(r.worst.front().strongest < 1e-9);
  CHECK(r.findings() >= 1);
}

TEST_CASE("complementary terms are proven to cover the box", "[coverage]") {
  // max(NEAR, not NEAR) >= 0.5 everywhere; at 0.45 the search must split around the crossing.
  const EngineModel m = with_rules(
      {input("d", 0, 3, {{"NEAR", Gaussian{0, 0.5}}}), input("c", -1, 1, {{"ANY", Constant{1.0}}})},
      {output("v", 0, 1, {{"SLOW", Gaussian{0.2, 0.1}}, {"FAST", Gaussian{0.8, 0.1}}})},
      {rule({is(0, 0), is(1, 0)}, {is(0, 0)}), rule({is(0, 0, {Hedge::Not})}, {is(0, 1)})});
  const ExactCoverage exact = exact_coverage(m, exact_options(0.45, 100'000, 1.0 / 1024));
  CHECK(exact.proven);
  CHECK(exact.uncovered.empty());
  CHECK(exact.undecided.empty());
  CHECK(exact.lowest_bound >= 0.45);
  CHECK(exact.tree.size() > 1);  // it had to split
  // At exactly 0.5 the crossing point itself has strength 0.5: not provable, never uncovered.
  const ExactCoverage at_half = exact_coverage(m, exact_options(0.5, 20'000, 1.0 / 1024));
  CHECK_FALSE(at_half.proven);
  CHECK(at_half.uncovered.empty());
}

TEST_CASE("every sampled point below the threshold lies in a reported box", "[coverage]") {
  // Two inputs, a curved gap: the region where both Gaussians are weak.
  const EngineModel m =
      with_rules({input("a", -2, 2, {{"P", Gaussian{-1, 0.6}}, {"Q", Gaussian{1, 0.4}}}),
                  input("b", 0, 3, {{"N", Gaussian{0, 0.8}}})},
                 {output("y", 0, 1, {{"A", Gaussian{0.3, 0.1}}, {"B", Gaussian{0.7, 0.1}}})},
                 {rule({is(0, 0), is(1, 0)}, {is(0, 0)}), rule({is(0, 1)}, {is(0, 1)})});
  const ExactCoverage exact = exact_coverage(m, exact_options(0.3, 50'000, 1.0 / 256));
  const ActivationEvaluator evaluator(m, active_rules(m));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ua(-2, 2), ub(0, 3);
  int below = 0;
  for (int k = 0; k < 20'000; ++k) {
    const std::vector<double> x = {ua(rng), ub(rng)};
    std::vector<double> act(2);
    evaluator.at(x, act);
    if (std::max(act[0], act[1]) >= 0.3) continue;
    ++below;
    bool inside = false;
    for (const Box& b : exact.uncovered) inside = inside || b.contains(x);
    for (const Box& b : exact.undecided) inside = inside || b.contains(x);
    INFO("a = " << x[0] << ", b = " << x[1]);
    REQUIRE(inside);
    REQUIRE_FALSE(exact.proven_covered(x));
  }
  CHECK(below > 100);  // the test saw the gap
}

TEST_CASE("per-rule statistics: dead, subsumed, overlapping, unused", "[coverage]") {
  // x in [0, 10]: LOW, HIGH as in gap_model, plus MID never used; z in [0, 1] with P.
  std::vector<InputVariable> inputs = {
      input("x", 0, 10,
            {{"LOW", Triangle{0, 0, 4}}, {"HIGH", Triangle{6, 10, 10}}, {"MID", Triangle{3, 5, 7}}}),
      input("z", 0, 1, {{"P", Ramp{0, 1}}})};
  std::vector<OutputVariable> outputs = {
      output("y", 0, 1,
             {{"A", Triangle{0, 0.1, 0.2}}, {"A2", Triangle{0.1, 0.2, 0.3}}, {"B", Triangle{0.8, 0.9, 1}}})};
  const EngineModel m =
      with_rules(std::move(inputs), std::move(outputs),
                 {
                     rule({is(0, 0)}, {is(0, 0)}),            // 1: LOW -> A
                     rule({is(0, 0), is(1, 0)}, {is(0, 0)}),  // 2: LOW and P -> A (subsumed by 1)
                     rule({is(0, 0), is(0, 1)}, {is(0, 2)}),  // 3: LOW and HIGH -> B (dead)
                     rule({is(1, 0)}, {is(0, 2)}),            // 4: P -> B (contradicts 1 where both fire)
                     rule({is(1, 0)}, {is(0, 1)}),            // 5: P -> A2 (near A: no contradiction)
                 });
  CoverageOptions options;
  options.samples = 50'000;
  const CoverageReport r = analyze_coverage(m, options);
  REQUIRE(r.rule_statistics.size() == 5);
  CHECK_FALSE(r.rule_statistics[0].dead);
  CHECK(r.rule_statistics[2].dead);  // x is LOW and x is HIGH never reaches 0.1 (own search)
  CHECK(r.rule_statistics[2].max_sampled < 0.1);
  REQUIRE(r.subsumed.size() == 1);
  CHECK(r.subsumed[0].rule == RuleRef{0, 1});
  CHECK(r.subsumed[0].by == RuleRef{0, 0});
  CHECK(r.subsumed[0].proven);
  // Rules 1 and 4 both reach 1 at x = 0, z = 1 and ask for A (0.1) vs B (0.9): 0.8 apart.
  bool found_conflict = false;
  for (const Overlap& o : r.overlaps) {
    CHECK_FALSE((o.first == RuleRef{0, 0} && o.second == RuleRef{0, 4}));  // A vs A2 are 0.1 apart
    if (o.first == RuleRef{0, 0} && o.second == RuleRef{0, 3}) {
      found_conflict = true;
      CHECK(o.degree > 0.9);
      REQUIRE(o.conflicts.size() == 1);
      CHECK(o.conflicts[0].find("A vs B") != std::string::npos);
    }
  }
  CHECK(found_conflict);
  REQUIRE(r.unused_terms.size() == 1);
  CHECK(r.unused_terms[0].name == "x.MID");
  // Strongest fractions add up to one.
  double total = 0;
  for (const RuleStatistics& s : r.rule_statistics) total += s.strongest_fraction;
  CHECK(total == Approx(1.0));
}

TEST_CASE("disabled rules and blocks take no part", "[coverage]") {
  EngineModel m = gap_model();
  m.rule_blocks[0].rules[1].enabled = false;
  CHECK(active_rules(m).size() == 1);
  const ExactCoverage exact = exact_coverage(m, exact_options(0.1, 100'000, 1.0 / 1024));
  // Without HIGH everything above 3.6 is uncovered.
  CHECK(exact.uncovered_fraction + exact.undecided_fraction >= 0.64 - 1e-9);
  m.rule_blocks[0].enabled = false;
  CHECK(active_rules(m).empty());
  CHECK_THROWS_AS(analyze_coverage(m), std::invalid_argument);
}

TEST_CASE("an unbounded input is an error", "[coverage]") {
  EngineModel m = gap_model();
  m.inputs[0].maximum = kInf;
  CHECK_THROWS_AS(input_box(m), std::invalid_argument);
  CHECK_THROWS_WITH(analyze_coverage(m), Catch::Contains("'x'"));
}

namespace {

// course [-1, 1] with RIGHT / STRAIGHT / LEFT, sides rgt/lft [0, 3] with NEAR; yaw [-2, 2].
EngineModel mirror_model(bool symmetric) {
  std::vector<InputVariable> inputs = {
      input("course", -1, 1,
            {{"RIGHT", Gaussian{-1, 0.5}}, {"STRAIGHT", Gaussian{0, 0.3}}, {"LEFT", Gaussian{1, 0.5}}}),
      input("rgt", 0, 3, {{"NEAR", Gaussian{0, 0.5}}}), input("lft", 0, 3, {{"NEAR", Gaussian{0, 0.5}}})};
  std::vector<OutputVariable> outputs = {
      output("yaw", -2, 2, {{"TR", Gaussian{-1, 0.3}}, {"NT", Gaussian{0, 0.3}}, {"TL", Gaussian{1, 0.3}}}),
      output("speed", 0, 2, {{"LOW", Gaussian{0.5, 0.2}}})};
  std::vector<Rule> rules = {rule({is(0, 1)}, {is(0, 1)}),
                             rule({is(0, 0), is(1, 0, {Hedge::Not})}, {is(0, 0), is(1, 0)}),
                             rule({is(0, 2), is(symmetric ? 2 : 1, 0, {Hedge::Not})}, {is(0, 2), is(1, 0)})};
  return with_rules(std::move(inputs), std::move(outputs), std::move(rules));
}

}  // namespace

TEST_CASE("mirror maps: parsing and validation", "[coverage][symmetry]") {
  const EngineModel m = mirror_model(true);
  std::string error;
  auto map = parse_mirror_spec(m, "course=-course, rgt<->lft, yaw -> -yaw", error);
  INFO(error);
  REQUIRE(map);
  CHECK(map->inputs[0].target == 0);
  CHECK(map->inputs[0].sign == -1.0);
  CHECK(map->inputs[1].target == 2);
  CHECK(map->inputs[2].target == 1);
  CHECK(map->outputs[0].sign == -1.0);
  CHECK(map->outputs[1].target == 1);  // speed: unlisted, itself
  CHECK(map->outputs[1].sign == 1.0);
  // A one-way swap implies its reverse.
  map = make_mirror_map(m, {{"rgt", "lft"}}, error);
  REQUIRE(map);
  CHECK(map->inputs[2].target == 1);

  CHECK_FALSE(parse_mirror_spec(m, "nope=-course", error));
  CHECK(error.find("nope") != std::string::npos);
  CHECK_FALSE(parse_mirror_spec(m, "course=yaw", error));  // input onto an output
  CHECK_FALSE(parse_mirror_spec(m, "rgt=-rgt", error));    // [0, 3] does not mirror onto [-3, 0]
  CHECK(error.find("range") != std::string::npos);
  CHECK_FALSE(parse_mirror_spec(m, "rgt=lft,lft=lft", error));  // not a permutation
  CHECK_FALSE(parse_mirror_spec(m, "course", error));           // not an assignment
}

TEST_CASE("structural symmetry finds rules without a mirror image", "[coverage][symmetry]") {
  std::string error;
  const EngineModel good = mirror_model(true);
  const auto map = parse_mirror_spec(good, "course=-course,rgt<->lft,yaw=-yaw", error);
  REQUIRE(map);
  const SymmetryReport s = structural_symmetry(good, *map);
  CHECK(s.unmirrored_rules.empty());
  CHECK(s.unmirrored_terms.empty());
  const EngineModel bad = mirror_model(false);  // rule 3 tests rgt where its image needs lft
  const SymmetryReport t = structural_symmetry(bad, *map);
  REQUIRE(t.unmirrored_rules.size() == 2);  // rule 2's image is not rule 3 any more, and vice versa
  CHECK(t.unmirrored_rules[0] == RuleRef{0, 1});
  CHECK(t.unmirrored_rules[1] == RuleRef{0, 2});
}

TEST_CASE("numeric symmetry finds the largest output asymmetry", "[coverage][symmetry]") {
  const EngineModel m = mirror_model(true);
  std::string error;
  const auto map = parse_mirror_spec(m, "course=-course,rgt<->lft,yaw=-yaw", error);
  REQUIRE(map);
  CoverageOptions options;
  options.samples = 1000;
  options.symmetry_samples = 2000;
  // An odd yaw and an even speed are symmetric; a yaw offset of 0.25 is not, by 0.5 everywhere:
  // yaw(mirror x) - (-yaw(x)) = (-c + 0.25) + (c + 0.25).
  const OutputEvaluator symmetric = [](std::span<const double> x, std::span<double> y) {
    y[0] = x[0] + 0.1 * (x[2] - x[1]);
    y[1] = 1.0 + x[1] * x[2];
  };
  const OutputEvaluator offset = [](std::span<const double> x, std::span<double> y) {
    y[0] = x[0] + 0.25;
    y[1] = x[1];  // speed follows the right side only: asymmetric by |lft - rgt|, at most 3
  };
  CoverageReport r = analyze_coverage(m, options, &*map, symmetric);
  REQUIRE(r.symmetry);
  REQUIRE(r.symmetry->outputs.size() == 2);
  CHECK(r.symmetry->outputs[0].asymmetry < 1e-12);
  CHECK(r.symmetry->outputs[1].asymmetry < 1e-12);
  r = analyze_coverage(m, options, &*map, offset);
  CHECK(r.symmetry->outputs[0].asymmetry == Approx(0.5));
  CHECK(r.symmetry->outputs[0].relative == Approx(0.5 / 4));
  // The compass search climbs to the corner |lft - rgt| = 3 (the samples alone stop short).
  CHECK(r.symmetry->outputs[1].asymmetry == Approx(3.0).margin(1e-6));
  const auto& at = r.symmetry->outputs[1].at;
  CHECK(std::fabs(at[2] - at[1]) == Approx(3.0).margin(1e-6));
}

TEST_CASE("the quasi-random sequence is seeded and equidistributed", "[coverage]") {
  QuasiRandom a(6, 1), b(6, 1), c(6, 2);
  std::vector<double> pa(6), pb(6), pc(6);
  std::vector<int> lower_half(6, 0);
  bool differs = false;
  constexpr int kCount = 100'000;
  for (int k = 0; k < kCount; ++k) {
    a.next(pa);
    b.next(pb);
    c.next(pc);
    REQUIRE(pa == pb);
    differs = differs || pa != pc;
    for (int d = 0; d < 6; ++d) {
      REQUIRE(pa[d] >= 0.0);
      REQUIRE(pa[d] < 1.0);
      lower_half[d] += pa[d] < 0.5;
    }
  }
  CHECK(differs);
  // Low discrepancy: far closer to 1/2 than the ~0.0016 standard deviation of random points.
  for (int d = 0; d < 6; ++d) CHECK(lower_half[d] / double(kCount) == Approx(0.5).margin(2e-4));
}

TEST_CASE("term centroids", "[coverage]") {
  CHECK(term_centroid({"T", Triangle{0, 1, 2}}, 0, 4) == Approx(1.0).margin(1e-6));
  // Cut at -1, 2 sd below its mean: the centroid moves up by sd * phi(2) / Phi(2) = 0.01105
  // (truncated normal); the 1000-sample midpoint rule is far more accurate than the 1e-4 margin.
  CHECK(term_centroid({"G", Gaussian{-0.6, 0.2}}, -1, 3) == Approx(-0.6 + 0.01105).margin(1e-4));
  CHECK(std::isnan(term_centroid({"T", Triangle{5, 6, 7}}, 0, 4)));  // no area in the range
  CHECK(std::isnan(term_centroid({"T", Triangle{0, 1, 2}}, 0, kInf)));
}

TEST_CASE("without an evaluator the symmetry check runs the compiled engine", "[coverage][symmetry]") {
  std::string error;
  CoverageOptions options;
  options.samples = 1000;
  options.symmetry_samples = 5000;
  const EngineModel good = mirror_model(true);
  const auto map = parse_mirror_spec(good, "course=-course,rgt<->lft,yaw=-yaw", error);
  REQUIRE(map);
  const CoverageReport symmetric = analyze_coverage(good, options, &*map);
  REQUIRE(symmetric.symmetry);
  REQUIRE(symmetric.symmetry->outputs.size() == 2);
  // Mirrored inputs give exactly mirrored memberships and sums (the engine's centroid over a
  // symmetric grid): what remains is rounding, far below 1e-9 of the range.
  CHECK(symmetric.symmetry->outputs[0].relative < 1e-9);
  CHECK(symmetric.symmetry->outputs[1].relative < 1e-9);
  // Rule 3 tests rgt where its image needs lft: with the target left (course 1) and a wall on
  // the right only, it holds back the left turn, while at the mirrored point (target right,
  // wall left) rule 2 turns right at full strength: the yaw rates differ by far more than 0.3.
  const CoverageReport asymmetric = analyze_coverage(mirror_model(false), options, &*map);
  REQUIRE(asymmetric.symmetry);
  CHECK(asymmetric.symmetry->outputs[0].asymmetry > 0.3);
  CHECK(asymmetric.findings() > symmetric.findings());
}

TEST_CASE("the sampled degrees are the engine's, and agree with the antecedent evaluator", "[coverage]") {
  // Hedges, `or`, a non-Minimum conjunction and a weight: the engine's trace and the analysis'
  // own antecedent evaluator (used for Proportional blocks and dead-rule searches) must give
  // the same degrees.
  EngineModel m = mirror_model(true);
  m.rule_blocks[0].conjunction = TNorm::AlgebraicProduct;
  Rule either = rule({is(1, 0, {Hedge::Very}), is(2, 0, {Hedge::Somewhat})}, {is(0, 1)}, 0.7);
  either.antecedent.back().kind = AntecedentNode::Kind::Or;
  m.rule_blocks[0].rules.push_back(either);
  const std::vector<RuleRef> rules = active_rules(m);
  const ActivationEvaluator own(m, rules);
  CoverageOptions options;
  options.samples = 20'000;
  options.threshold = 0.05;
  const CoverageReport r = analyze_coverage(m, options);
  // The report's largest sampled degree of each rule, recomputed at the point where it was
  // found, by the other evaluator.
  for (std::size_t k = 0; k < rules.size(); ++k) {
    std::vector<double> act(rules.size());
    own.at(r.rule_statistics[k].max_sampled_at, act);
    INFO("rule " << rule_label(rules[k]));
    // Both multiply the same memberships in the same order: equal to rounding.
    CHECK(act[k] == Approx(r.rule_statistics[k].max_sampled).margin(1e-12));
  }
  CHECK(r.inconsistent_samples == 0);
}

TEST_CASE("status_at names the leaf's verdict", "[coverage]") {
  const ExactCoverage exact = exact_coverage(gap_model(), exact_options(0.1, 100'000, 1.0 / 1024));
  using Status = ExactCoverage::Node::Status;
  CHECK(exact.status_at(std::vector<double>{1.0}) == Status::Covered);
  CHECK(exact.status_at(std::vector<double>{5.0}) == Status::Uncovered);
  CHECK(exact.status_at(std::vector<double>{9.0}) == Status::Covered);
}
