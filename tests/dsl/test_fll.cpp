// SPDX-License-Identifier: GPL-3.0-or-later
// One case per element of the FLL language (fuzzylite 6's FllExporter output and what its
// FllImporter reads), checked on the model it produces.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "dsl/rulebase.hpp"
#include "fuzzy_engine/names.hpp"

namespace {
using namespace fuzzynav;
using fuzzy::EngineModel;

EngineModel load(const std::string& text) {
  const dsl::LoadResult result = dsl::parse_rulebase(text, dsl::Format::Fll, "t.fll");
  INFO(dsl::format(result.diagnostics));
  REQUIRE(result.model.has_value());
  return *result.model;
}

std::vector<dsl::Diagnostic> diagnostics(const std::string& text) {
  return dsl::parse_rulebase(text, dsl::Format::Fll, "t.fll").diagnostics;
}

bool has_message(const std::vector<dsl::Diagnostic>& list, const std::string& part) {
  for (const auto& d : list)
    if (d.message.find(part) != std::string::npos) return true;
  return false;
}

// A small valid engine; tests append or replace what they look at.
const std::string kInput = "InputVariable: x\n  range: 0 1\n  term: A Triangle 0 0.5 1\n";
const std::string kOutput =
    "OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  term: Z "
    "Triangle 0 0.5 1\n";
const std::string kBlock = "RuleBlock: rb\n  implication: Minimum\n  rule: if x is A then y is Z\n";
const std::string kEngine = kInput + kOutput + kBlock;

// An engine whose input has one term of the given definition (e.g. "Bell 1 2 3").
fuzzy::TermShape shape_of(const std::string& definition) {
  const EngineModel model =
      load("InputVariable: x\n  range: -10 10\n  term: T " + definition + "\n  term: A Triangle 0 0.5 1\n" +
           kOutput + "RuleBlock: rb\n  implication: Minimum\n  rule: if x is T then y is Z\n");
  return model.inputs.at(0).terms.at(0).shape;
}
}  // namespace

TEST_CASE("FLL: the Engine section gives the name and description", "[fll]") {
  const EngineModel m = load("Engine: my engine\ndescription: what it does\n" + kEngine);
  CHECK(m.name == "my engine");
  CHECK(m.description == "what it does");
  CHECK(m.semantics == fuzzy::Semantics::Fuzzylite);
  const EngineModel anonymous = load(kEngine);
  CHECK(anonymous.name.empty());
}

TEST_CASE("FLL: the engine description may come before any section, as fuzzylite reads it", "[fll]") {
  CHECK(load("description: first\n" + kEngine).description == "first");
}

TEST_CASE("FLL: an input variable's description, enabled, range and lock-range", "[fll]") {
  const EngineModel m = load(
      "InputVariable: x\n  description: a distance (m)\n  enabled: false\n  range: -1.5 2.25\n"
      "  lock-range: true\n  term: A Triangle 0 0.5 1\n" +
      kOutput + kBlock);
  const auto& x = m.inputs.at(0);
  CHECK(x.name == "x");
  CHECK(x.description == "a distance (m)");
  CHECK_FALSE(x.enabled);
  CHECK(x.minimum == -1.5);
  CHECK(x.maximum == 2.25);
  CHECK(x.lock_range);
  const EngineModel defaults = load(kEngine);
  CHECK(defaults.inputs.at(0).enabled);
  CHECK_FALSE(defaults.inputs.at(0).lock_range);
}

TEST_CASE("FLL: an output variable's aggregation, defuzzifier, default and lock-previous", "[fll]") {
  const EngineModel m = load(kInput +
                             "OutputVariable: y\n  enabled: true\n  range: 0 1\n  lock-range: true\n"
                             "  aggregation: AlgebraicSum\n  defuzzifier: Bisector 250\n  default: 0.25\n"
                             "  lock-previous: true\n  term: Z Triangle 0 0.5 1\n" +
                             kBlock);
  const auto& y = m.outputs.at(0);
  CHECK(y.lock_range);
  CHECK(y.aggregation == fuzzy::SNorm::AlgebraicSum);
  REQUIRE(y.defuzzifier);
  CHECK(y.defuzzifier->kind == fuzzy::DefuzzifierKind::Bisector);
  CHECK(y.defuzzifier->resolution == 250);
  CHECK(y.default_value == 0.25);
  CHECK(y.lock_previous);
}

TEST_CASE("FLL: default nan, and fuzzylite's defaults when settings are left out", "[fll]") {
  const EngineModel m = load(kInput +
                             "OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n"
                             "  defuzzifier: Centroid\n  default: nan\n  term: Z Triangle 0 0.5 1\n" +
                             kBlock);
  const auto& y = m.outputs.at(0);
  CHECK(std::isnan(y.default_value));
  CHECK(y.defuzzifier->resolution == 100);  // fuzzylite's default resolution
  CHECK_FALSE(y.lock_previous);
  CHECK_FALSE(m.rule_blocks.at(0).activation.has_value());  // General when absent
  CHECK_FALSE(m.rule_blocks.at(0).conjunction.has_value());
}

TEST_CASE("FLL: every defuzzifier, with its resolution or weighted type", "[fll]") {
  using fuzzy::DefuzzifierKind;
  for (const auto& [name, kind] : fuzzy::defuzzifier_names()) {
    const bool weighted = kind == DefuzzifierKind::WeightedAverage || kind == DefuzzifierKind::WeightedSum;
    const std::string parameter = weighted ? " TakagiSugeno" : " 37";
    const std::string terms = weighted ? "  term: Z Constant 0.5\n" : "  term: Z Triangle 0 0.5 1\n";
    const EngineModel m =
        load(kInput + "OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: " +
             std::string(name) + parameter + "\n" + terms + kBlock);
    const auto& d = m.outputs.at(0).defuzzifier;
    REQUIRE(d);
    CHECK(d->kind == kind);
    if (weighted)
      CHECK(d->weighted_type == fuzzy::WeightedType::TakagiSugeno);
    else
      CHECK(d->resolution == 37);
  }
  const EngineModel automatic = load(kInput +
                                     "OutputVariable: y\n  range: 0 1\n  defuzzifier: WeightedAverage\n"
                                     "  term: Z Constant 0.5\n" +
                                     kBlock);
  CHECK(automatic.outputs.at(0).defuzzifier->weighted_type == fuzzy::WeightedType::Automatic);
}

TEST_CASE("FLL: 'none' for aggregation and defuzzifier (a disabled output needs neither)", "[fll]") {
  const EngineModel m = load(kInput + kOutput +
                             "OutputVariable: unused\n  enabled: false\n  range: 0 1\n"
                             "  aggregation: none\n  defuzzifier: none\n  term: Q Triangle 0 0.5 1\n" +
                             kBlock);
  CHECK_FALSE(m.outputs.at(1).aggregation.has_value());
  CHECK_FALSE(m.outputs.at(1).defuzzifier.has_value());
  CHECK_FALSE(m.outputs.at(1).enabled);
}

TEST_CASE("FLL: every T-norm and S-norm in the rule block settings", "[fll]") {
  for (const auto& [tname, tnorm] : fuzzy::tnorm_names())
    for (const auto& [sname, snorm] : fuzzy::snorm_names()) {
      const EngineModel m =
          load(kInput + kOutput + "RuleBlock: rb\n  enabled: false\n  conjunction: " + std::string(tname) +
               "\n  disjunction: " + std::string(sname) + "\n  implication: " + std::string(tname) +
               "\n  rule: if x is A then y is Z\n");
      const auto& b = m.rule_blocks.at(0);
      CHECK(b.conjunction == tnorm);
      CHECK(b.disjunction == snorm);
      CHECK(b.implication == tnorm);
      CHECK_FALSE(b.enabled);
    }
  const EngineModel aggregation = load(kInput +
                                       "OutputVariable: y\n  range: 0 1\n  aggregation: NormalizedSum\n"
                                       "  defuzzifier: Centroid 100\n  term: Z Triangle 0 0.5 1\n" +
                                       kBlock);
  CHECK(aggregation.outputs.at(0).aggregation == fuzzy::SNorm::NormalizedSum);
}

TEST_CASE("FLL: activation methods and their parameters", "[fll]") {
  using fuzzy::ActivationKind;
  using fuzzy::Comparison;
  const auto activation = [](const std::string& text) {
    const EngineModel m =
        load(kInput + kOutput + "RuleBlock: rb\n  implication: Minimum\n  activation: " + text +
             "\n  rule: if x is A then y is Z\n");
    return m.rule_blocks.at(0).activation;
  };
  CHECK(activation("General")->kind == ActivationKind::General);
  CHECK(activation("Proportional")->kind == ActivationKind::Proportional);
  const auto highest = activation("Highest 2");
  CHECK(highest->kind == ActivationKind::Highest);
  CHECK(highest->number_of_rules == 2);
  CHECK(activation("Lowest 3")->number_of_rules == 3);
  const auto first = activation("First 3 0.0");
  CHECK(first->kind == ActivationKind::First);
  CHECK(first->number_of_rules == 3);
  CHECK(first->threshold == 0.0);
  const auto last = activation("Last 2 0.25");
  CHECK(last->kind == ActivationKind::Last);
  CHECK(last->threshold == 0.25);
  const auto first_default = activation("First");  // fuzzylite's defaults: 1 rule, threshold 0
  CHECK(first_default->number_of_rules == 1);
  CHECK(first_default->threshold == 0.0);
  const auto threshold = activation("Threshold >= 0.1");
  CHECK(threshold->kind == ActivationKind::Threshold);
  CHECK(threshold->comparison == Comparison::GreaterThanOrEqualTo);
  CHECK(threshold->threshold == 0.1);
  for (const auto& [text, comparison] : fuzzy::comparison_names())
    CHECK(activation("Threshold " + std::string(text) + " 0.5")->comparison == comparison);
  CHECK_FALSE(activation("none").has_value());
}

TEST_CASE("FLL: every term type with its parameters, and the optional trailing height", "[fll]") {
  using namespace fuzzy;
  const auto bell = std::get<Bell>(shape_of("Bell 1 2 3"));
  CHECK((bell.center == 1 && bell.width == 2 && bell.slope == 3 && bell.height == 1));
  CHECK(std::get<Bell>(shape_of("Bell 1 2 3 0.5")).height == 0.5);
  const auto binary = std::get<Binary>(shape_of("Binary 1 2 0.25"));
  CHECK((binary.start == 1 && binary.direction == 2 && binary.height == 0.25));
  const auto concave = std::get<Concave>(shape_of("Concave 1 2"));
  CHECK((concave.inflection == 1 && concave.end == 2));
  CHECK(std::get<Constant>(shape_of("Constant 4.5")).value == 4.5);
  const auto cosine = std::get<Cosine>(shape_of("Cosine 1 2 0.5"));
  CHECK((cosine.center == 1 && cosine.width == 2 && cosine.height == 0.5));
  const auto gaussian = std::get<Gaussian>(shape_of("Gaussian 1 2"));
  CHECK((gaussian.mean == 1 && gaussian.standard_deviation == 2 && gaussian.height == 1));
  const auto gp = std::get<GaussianProduct>(shape_of("GaussianProduct 1 2 3 4 0.5"));
  CHECK((gp.mean_a == 1 && gp.standard_deviation_a == 2 && gp.mean_b == 3 && gp.standard_deviation_b == 4 &&
         gp.height == 0.5));
  const auto pi = std::get<PiShape>(shape_of("PiShape 1 2 3 4"));
  CHECK((pi.bottom_left == 1 && pi.top_left == 2 && pi.top_right == 3 && pi.bottom_right == 4));
  const auto ramp = std::get<Ramp>(shape_of("Ramp 1 2 0.5"));
  CHECK((ramp.start == 1 && ramp.end == 2 && ramp.height == 0.5));
  const auto rectangle = std::get<Rectangle>(shape_of("Rectangle 1 2"));
  CHECK((rectangle.start == 1 && rectangle.end == 2));
  const auto sigmoid = std::get<Sigmoid>(shape_of("Sigmoid 1 2"));
  CHECK((sigmoid.inflection == 1 && sigmoid.slope == 2));
  const auto sd = std::get<SigmoidDifference>(shape_of("SigmoidDifference 1 2 3 4 0.5"));
  CHECK((sd.left == 1 && sd.rising == 2 && sd.falling == 3 && sd.right == 4 && sd.height == 0.5));
  const auto sp = std::get<SigmoidProduct>(shape_of("SigmoidProduct 1 2 3 4"));
  CHECK((sp.left == 1 && sp.rising == 2 && sp.falling == 3 && sp.right == 4));
  const auto spike = std::get<Spike>(shape_of("Spike 1 2"));
  CHECK((spike.center == 1 && spike.width == 2));
  const auto s = std::get<SShape>(shape_of("SShape 1 2 0.5"));
  CHECK((s.start == 1 && s.end == 2 && s.height == 0.5));
  const auto trapezoid = std::get<Trapezoid>(shape_of("Trapezoid 1 2 3 4"));
  CHECK((trapezoid.vertex_a == 1 && trapezoid.vertex_b == 2 && trapezoid.vertex_c == 3 &&
         trapezoid.vertex_d == 4));
  const auto triangle = std::get<Triangle>(shape_of("Triangle 1 2 3 0.75"));
  CHECK((triangle.vertex_a == 1 && triangle.vertex_b == 2 && triangle.vertex_c == 3 &&
         triangle.height == 0.75));
  const auto z = std::get<ZShape>(shape_of("ZShape 1 2"));
  CHECK((z.start == 1 && z.end == 2 && z.height == 1));
}

TEST_CASE("FLL: Discrete takes x y pairs, with an odd last value as its height", "[fll]") {
  const auto d = std::get<fuzzy::Discrete>(shape_of("Discrete 0 0 0.5 1 1 0"));
  REQUIRE(d.points.size() == 3);
  CHECK(d.points[1] == std::pair<double, double>(0.5, 1.0));
  CHECK(d.height == 1.0);
  const auto h = std::get<fuzzy::Discrete>(shape_of("Discrete 0 0 1 1 0.4"));
  CHECK(h.points.size() == 2);
  CHECK(h.height == 0.4);
}

TEST_CASE("FLL: Takagi-Sugeno outputs with Constant and Linear terms", "[fll]") {
  const EngineModel m = load(
      "InputVariable: a\n  range: 0 1\n  term: A Triangle 0 0.5 1\nInputVariable: b\n  range: 0 1\n"
      "  term: B Triangle 0 0.5 1\nOutputVariable: y\n  range: 0 10\n"
      "  defuzzifier: WeightedAverage TakagiSugeno\n  term: C Constant 2.5\n"
      "  term: L Linear 1 2 3\n  term: M Linear 4 5\nRuleBlock: rb\n  conjunction: Minimum\n"
      "  rule: if a is A and b is B then y is C\n  rule: if a is A then y is L\n"
      "  rule: if b is B then y is M\n");
  const auto& terms = m.outputs.at(0).terms;
  CHECK(std::get<fuzzy::Constant>(terms.at(0).shape).value == 2.5);
  CHECK(std::get<fuzzy::Linear>(terms.at(1).shape).coefficients == std::vector<double>{1, 2, 3});
  CHECK(std::get<fuzzy::Linear>(terms.at(2).shape).coefficients == std::vector<double>{4, 5});
}

TEST_CASE("FLL: numbers in every form fuzzylite reads", "[fll]") {
  const auto t = std::get<fuzzy::Triangle>(shape_of("Triangle -.5 5. +1e-1 1E0"));
  CHECK(t.vertex_a == -0.5);
  CHECK(t.vertex_b == 5.0);
  CHECK(t.vertex_c == 0.1);
  CHECK(t.height == 1.0);
  // 17 significant digits survive: FLL numbers are not rounded on input.
  CHECK(std::get<fuzzy::Gaussian>(shape_of("Gaussian 0.12345678901234567 1")).mean == 0.12345678901234567);
}

TEST_CASE("FLL: # comments anywhere, as fuzzylite strips them", "[fll]") {
  const EngineModel m = load(
      "# a header comment\nEngine: e # after the name\n# between\n"
      "InputVariable: x   # after a header\n  description: text # not part of it\n"
      "  range: 0 1#no space\n  term: A Triangle 0 0.5 1 # after a term\n" +
      kOutput +
      "RuleBlock: rb # c\n  implication: Minimum\n  rule: if x is A then y is Z # after a rule\n"
      "# at the end, without a newline");
  CHECK(m.name == "e");
  CHECK(m.inputs.at(0).name == "x");
  CHECK(m.inputs.at(0).description == "text");
  CHECK(m.inputs.at(0).maximum == 1.0);
  CHECK(m.rule_blocks.at(0).name == "rb");
  CHECK(m.rule_blocks.at(0).rules.at(0).text == "if x is A then y is Z");
}

TEST_CASE("FLL: CRLF line endings, tabs and no final newline", "[fll]") {
  std::string text =
      "InputVariable:\tx\r\n\trange:\t0\t1\r\n\tterm: A Triangle 0 0.5 1\r\n" + kOutput + kBlock;
  text.pop_back();  // no final newline
  const EngineModel m = load(text);
  CHECK(m.inputs.at(0).name == "x");
  CHECK(m.inputs.at(0).maximum == 1.0);
  CHECK(m.rule_blocks.at(0).rules.size() == 1);
}

TEST_CASE("FLL: names with digits, '_' and '.' (fuzzylite's name characters)", "[fll]") {
  const EngineModel m =
      load("InputVariable: sensor.1_front\n  range: 0 1\n  term: 2close Triangle 0 0.5 1\n" + kOutput +
           "RuleBlock: rb\n  implication: Minimum\n  rule: if sensor.1_front is 2close then y is Z\n");
  CHECK(m.inputs.at(0).name == "sensor.1_front");
  CHECK(m.rule_blocks.at(0).rules.at(0).propositions.at(0).term == 0);
}

TEST_CASE("FLL: a rule block without a name, several rule blocks, empty description", "[fll]") {
  const EngineModel m =
      load(kInput + kOutput +
           "RuleBlock:\n  implication: Minimum\n  rule: if x is A then y is Z\n"
           "RuleBlock: second\n  description:\n  implication: Minimum\n  rule: if x is A then y is Z\n");
  REQUIRE(m.rule_blocks.size() == 2);
  CHECK(m.rule_blocks[0].name.empty());
  CHECK(m.rule_blocks[1].name == "second");
  CHECK(m.rule_blocks[1].description.empty());
}

TEST_CASE("FLL: fuzzylite 5 keys are read as fuzzylite 6 reads them, with a warning", "[fll]") {
  const std::string text = kInput +
                           "OutputVariable: y\n  range: 0 1\n  accumulation: Maximum\n"
                           "  defuzzifier: Centroid 100\n  lock-valid: true\n  term: Z Triangle 0 0.5 1\n"
                           "RuleBlock: rb\n  activation: AlgebraicProduct\n  rule: if x is A then y is Z\n";
  const EngineModel m = load(text);
  CHECK(m.outputs.at(0).aggregation == fuzzy::SNorm::Maximum);
  CHECK(m.outputs.at(0).lock_previous);
  CHECK(m.rule_blocks.at(0).implication == fuzzy::TNorm::AlgebraicProduct);
  CHECK_FALSE(m.rule_blocks.at(0).activation.has_value());
  CHECK(has_message(diagnostics(text), "fuzzylite 5"));
}

TEST_CASE("FLL: the #@semantics and #@properties directives (comments to fuzzylite)", "[fll]") {
  const EngineModel m = load(
      "#@semantics: matlab\n#@properties: {\"mirror\": {\"x\": \"x\"}, \"note\": \"a # b\"}\n" + kEngine);
  CHECK(m.semantics == fuzzy::Semantics::Matlab);
  CHECK(m.properties_json == "{\"mirror\":{\"x\":\"x\"},\"note\":\"a # b\"}");
  // "#@" in a line that is not a directive is a plain comment.
  CHECK(load("#@@@@@ banner\n" + kEngine).semantics == fuzzy::Semantics::Fuzzylite);
}

TEST_CASE("FLL: a model comes with its warnings, errors mean no model", "[fll]") {
  const auto ok =
      dsl::parse_rulebase(kEngine + "  rule: if x is A then y is Z with 3\n", dsl::Format::Fll, "t.fll");
  CHECK(ok.model.has_value());
  CHECK(has_message(ok.diagnostics, "outside [0, 1]"));
  const auto bad =
      dsl::parse_rulebase(kEngine + "  rule: if x is B then y is Z\n", dsl::Format::Fll, "t.fll");
  CHECK_FALSE(bad.model.has_value());
  CHECK(dsl::has_errors(bad.diagnostics));
}

TEST_CASE("FLL: at most kMaxErrors errors are reported, then a note", "[fll]") {
  std::string text = kInput;
  for (int i = 0; i < 200; ++i) text += "  term: T" + std::to_string(i) + " Triangle 0 x 1\n";
  const auto result = dsl::parse_rulebase(text + kOutput + kBlock, dsl::Format::Fll, "t.fll");
  std::size_t errors = 0;
  for (const auto& d : result.diagnostics) errors += d.severity == dsl::Severity::Error;
  CHECK(errors == dsl::kMaxErrors);
  REQUIRE_FALSE(result.diagnostics.empty());
  CHECK(result.diagnostics.back().message.find("too many errors") != std::string::npos);
}
