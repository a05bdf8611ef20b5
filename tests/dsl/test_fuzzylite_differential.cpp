// SPDX-License-Identifier: GPL-3.0-or-later
// Differential tests against fuzzylite 6 (the installed libfuzzylite): for every valid FLL file,
// our parser and fuzzylite's FllImporter read the same structure, compared through fuzzylite's
// own API (names, ranges, term classes and parameters, settings, rule texts and programs); our
// FLL and JSON writers give files fuzzylite loads into engines with identical outputs.
#include <catch2/catch.hpp>

#include <fl/Headers.h>

#include <filesystem>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dsl/detail/membership.hpp"
#include "dsl/rulebase.hpp"
#include "fuzzy_engine/membership.hpp"
#include "fuzzy_engine/names.hpp"
#include "model_compare.hpp"

namespace {
using namespace fuzzynav;
namespace fs = std::filesystem;

std::vector<fs::path> valid_fll_files() {
  std::vector<fs::path> files;
  for (const char* directory : {"/rulebases", "/tests/dsl/data/valid"})
    for (const auto& entry : fs::directory_iterator(std::string(FUZZYNAV_SOURCE_DIR) + directory))
      if (entry.path().extension() == ".fll") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// fuzzylite prints to stdout instead of throwing for a bad rule; we check isLoaded() instead.
std::unique_ptr<fl::Engine> fuzzylite_engine(const std::string& text) {
  return std::unique_ptr<fl::Engine>(fl::FllImporter().fromString(text));
}

// A fuzzylite term's parameters through its getters, in our model's order (height last).
std::vector<double> fuzzylite_parameters(const fl::Term* term) {
  using namespace fl;
  if (const auto* t = dynamic_cast<const Bell*>(term))
    return {t->getCenter(), t->getWidth(), t->getSlope(), t->getHeight()};
  if (const auto* t = dynamic_cast<const Binary*>(term))
    return {t->getStart(), t->getDirection(), t->getHeight()};
  if (const auto* t = dynamic_cast<const Concave*>(term))
    return {t->getInflection(), t->getEnd(), t->getHeight()};
  if (const auto* t = dynamic_cast<const Constant*>(term)) return {t->getValue()};
  if (const auto* t = dynamic_cast<const Cosine*>(term))
    return {t->getCenter(), t->getWidth(), t->getHeight()};
  if (const auto* t = dynamic_cast<const Discrete*>(term)) {
    std::vector<double> p;
    for (const auto& xy : t->xy()) p.insert(p.end(), {xy.first, xy.second});
    p.push_back(t->getHeight());
    return p;
  }
  if (const auto* t = dynamic_cast<const Gaussian*>(term))
    return {t->getMean(), t->getStandardDeviation(), t->getHeight()};
  if (const auto* t = dynamic_cast<const GaussianProduct*>(term))
    return {t->getMeanA(), t->getStandardDeviationA(), t->getMeanB(), t->getStandardDeviationB(),
            t->getHeight()};
  if (const auto* t = dynamic_cast<const Linear*>(term)) return t->coefficients();
  if (const auto* t = dynamic_cast<const PiShape*>(term))
    return {t->getBottomLeft(), t->getTopLeft(), t->getTopRight(), t->getBottomRight(), t->getHeight()};
  if (const auto* t = dynamic_cast<const Ramp*>(term)) return {t->getStart(), t->getEnd(), t->getHeight()};
  if (const auto* t = dynamic_cast<const Rectangle*>(term))
    return {t->getStart(), t->getEnd(), t->getHeight()};
  if (const auto* t = dynamic_cast<const Sigmoid*>(term))
    return {t->getInflection(), t->getSlope(), t->getHeight()};
  if (const auto* t = dynamic_cast<const SigmoidDifference*>(term))
    return {t->getLeft(), t->getRising(), t->getFalling(), t->getRight(), t->getHeight()};
  if (const auto* t = dynamic_cast<const SigmoidProduct*>(term))
    return {t->getLeft(), t->getRising(), t->getFalling(), t->getRight(), t->getHeight()};
  if (const auto* t = dynamic_cast<const Spike*>(term))
    return {t->getCenter(), t->getWidth(), t->getHeight()};
  if (const auto* t = dynamic_cast<const SShape*>(term)) return {t->getStart(), t->getEnd(), t->getHeight()};
  if (const auto* t = dynamic_cast<const Trapezoid*>(term))
    return {t->getVertexA(), t->getVertexB(), t->getVertexC(), t->getVertexD(), t->getHeight()};
  if (const auto* t = dynamic_cast<const Triangle*>(term))
    return {t->getVertexA(), t->getVertexB(), t->getVertexC(), t->getHeight()};
  if (const auto* t = dynamic_cast<const ZShape*>(term)) return {t->getStart(), t->getEnd(), t->getHeight()};
  return {};
}

std::vector<double> our_parameters(const fuzzy::TermShape& shape) {
  return std::visit(
      [](const auto& t) -> std::vector<double> {
        using namespace fuzzy;
        using T = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<T, Bell>)
          return {t.center, t.width, t.slope, t.height};
        else if constexpr (std::is_same_v<T, Binary>)
          return {t.start, t.direction, t.height};
        else if constexpr (std::is_same_v<T, Concave>)
          return {t.inflection, t.end, t.height};
        else if constexpr (std::is_same_v<T, Constant>)
          return {t.value};
        else if constexpr (std::is_same_v<T, Cosine>)
          return {t.center, t.width, t.height};
        else if constexpr (std::is_same_v<T, Discrete>) {
          std::vector<double> p;
          for (const auto& [x, y] : t.points) p.insert(p.end(), {x, y});
          p.push_back(t.height);
          return p;
        } else if constexpr (std::is_same_v<T, Gaussian>)
          return {t.mean, t.standard_deviation, t.height};
        else if constexpr (std::is_same_v<T, GaussianProduct>)
          return {t.mean_a, t.standard_deviation_a, t.mean_b, t.standard_deviation_b, t.height};
        else if constexpr (std::is_same_v<T, Linear>)
          return t.coefficients;
        else if constexpr (std::is_same_v<T, Function>)
          return {};
        else if constexpr (std::is_same_v<T, PiShape>)
          return {t.bottom_left, t.top_left, t.top_right, t.bottom_right, t.height};
        else if constexpr (std::is_same_v<T, SigmoidDifference> || std::is_same_v<T, SigmoidProduct>)
          return {t.left, t.rising, t.falling, t.right, t.height};
        else if constexpr (std::is_same_v<T, Sigmoid>)
          return {t.inflection, t.slope, t.height};
        else if constexpr (std::is_same_v<T, Spike>)
          return {t.center, t.width, t.height};
        else if constexpr (std::is_same_v<T, Trapezoid>)
          return {t.vertex_a, t.vertex_b, t.vertex_c, t.vertex_d, t.height};
        else if constexpr (std::is_same_v<T, Triangle>)
          return {t.vertex_a, t.vertex_b, t.vertex_c, t.height};
        else
          return {t.start, t.end, t.height};
      },
      shape);
}

template <typename T>
std::string class_name(const T* object) {
  return object ? object->className() : "none";
}
template <typename Enum>
std::string our_name(const std::optional<Enum>& value) {
  return value ? std::string(fuzzy::name_of(*value)) : "none";
}

std::string collapse(const std::string& text) {
  std::istringstream words(text);
  std::string word, out;
  while (words >> word) out += (out.empty() ? "" : " ") + word;
  return out;
}

// Our antecedent program in fuzzylite's Antecedent::toPostfix() words.
std::string our_postfix(const fuzzy::Rule& rule, const fuzzy::EngineModel& model) {
  std::string out;
  for (const auto& node : rule.antecedent) {
    if (node.kind == fuzzy::AntecedentNode::Kind::And)
      out += " and";
    else if (node.kind == fuzzy::AntecedentNode::Kind::Or)
      out += " or";
    else {
      const auto& p = rule.propositions.at(static_cast<std::size_t>(node.proposition));
      const auto index = static_cast<std::size_t>(p.variable);
      const bool output = p.kind == fuzzy::VariableKind::Output;
      const std::string& name = output ? model.outputs.at(index).name : model.inputs.at(index).name;
      const auto& terms = output ? model.outputs.at(index).terms : model.inputs.at(index).terms;
      out += " " + name + " is";
      for (auto h : p.hedges) out += " " + std::string(fuzzy::name_of(h));
      if (p.term != fuzzy::kNoTerm) out += " " + terms.at(static_cast<std::size_t>(p.term)).name;
    }
  }
  return collapse(out);
}

std::string our_consequent(const fuzzy::Rule& rule, const fuzzy::EngineModel& model) {
  std::string out;
  for (std::size_t i = 0; i < rule.consequents.size(); ++i) {
    const auto& c = rule.consequents[i];
    const auto& v = model.outputs.at(static_cast<std::size_t>(c.variable));
    out += (i ? " and " : "") + v.name + " is";
    for (auto h : c.hedges) out += " " + std::string(fuzzy::name_of(h));
    out += " " + v.terms.at(static_cast<std::size_t>(c.term)).name;
  }
  return out;
}

template <typename OurVariable>
void compare_variable(const OurVariable& ours, const fl::Variable* theirs) {
  INFO("variable " << ours.name);
  CHECK(theirs->getName() == ours.name);
  CHECK(theirs->getDescription() == ours.description);
  CHECK(theirs->isEnabled() == ours.enabled);
  CHECK(theirs->getMinimum() == ours.minimum);
  CHECK(theirs->getMaximum() == ours.maximum);
  CHECK(theirs->isLockValueInRange() == ours.lock_range);
  REQUIRE(theirs->numberOfTerms() == ours.terms.size());
  for (std::size_t t = 0; t < ours.terms.size(); ++t) {
    const fl::Term* term = theirs->getTerm(t);
    INFO("term " << ours.terms[t].name);
    CHECK(term->getName() == ours.terms[t].name);
    CHECK(term->className() == std::string(fuzzy::term_type_name(ours.terms[t].shape)));
    CHECK(fuzzylite_parameters(term) == our_parameters(ours.terms[t].shape));
    // Our membership functions (used for the "term outside its range" warning) agree with
    // fuzzylite's on the whole range. Tolerance: both compute the same formula in double, but
    // pow/exp may be evaluated in a different order; 1e-12 of a degree in [0, 1] is far below
    // anything the warning's 1e-3 threshold could notice.
    if (std::holds_alternative<fuzzy::Linear>(ours.terms[t].shape)) continue;
    if (const auto* function = std::get_if<fuzzy::Function>(&ours.terms[t].shape)) {
      // The same formula text, and the same values: our parser's program against fuzzylite's
      // parse tree, over the range, with every variable still NaN (a fresh engine) in both.
      const auto* theirs_function = dynamic_cast<const fl::Function*>(term);
      REQUIRE(theirs_function);
      CHECK(theirs_function->getFormula() == function->formula);
      const fl::Engine* engine = theirs_function->getEngine();
      REQUIRE(engine);
      const std::vector<double> inputs(engine->numberOfInputVariables(), fl::nan);
      const std::vector<double> outputs(engine->numberOfOutputVariables(), fl::nan);
      for (int i = 0; i <= 200; ++i) {
        const double x = ours.minimum + (ours.maximum - ours.minimum) * i / 200.0;
        const double a = fuzzy::membership(ours.terms[t].shape, x, inputs, outputs), b = term->membership(x);
        CHECK(((std::isnan(a) && std::isnan(b)) || a == b));
      }
      continue;
    }
    for (int i = 0; i <= 200; ++i) {
      const double x = ours.minimum + (ours.maximum - ours.minimum) * i / 200.0;
      CHECK(dsl::detail::membership(ours.terms[t].shape, x) == Approx(term->membership(x)).margin(1e-12));
    }
  }
}

void compare(const fuzzy::EngineModel& ours, const fl::Engine& theirs) {
  CHECK(theirs.getName() == ours.name);
  CHECK(theirs.getDescription() == ours.description);
  REQUIRE(theirs.numberOfInputVariables() == ours.inputs.size());
  for (std::size_t i = 0; i < ours.inputs.size(); ++i)
    compare_variable(ours.inputs[i], theirs.getInputVariable(i));
  REQUIRE(theirs.numberOfOutputVariables() == ours.outputs.size());
  for (std::size_t i = 0; i < ours.outputs.size(); ++i) {
    const fuzzy::OutputVariable& o = ours.outputs[i];
    const fl::OutputVariable* f = theirs.getOutputVariable(i);
    compare_variable(o, f);
    INFO("output " << o.name);
    CHECK(class_name(f->fuzzyOutput()->getAggregation()) == our_name(o.aggregation));
    CHECK(class_name(f->getDefuzzifier()) ==
          (o.defuzzifier ? std::string(fuzzy::name_of(o.defuzzifier->kind)) : "none"));
    if (const auto* integral = dynamic_cast<const fl::IntegralDefuzzifier*>(f->getDefuzzifier()))
      CHECK(integral->getResolution() == o.defuzzifier->resolution);
    if (const auto* weighted = dynamic_cast<const fl::WeightedDefuzzifier*>(f->getDefuzzifier()))
      CHECK(weighted->getTypeName() == std::string(fuzzy::name_of(o.defuzzifier->weighted_type)));
    CHECK(fl::Op::str(f->getDefaultValue(), 17) == fl::Op::str(o.default_value, 17));  // NaN equals NaN
    CHECK(f->isLockPreviousValue() == o.lock_previous);
  }
  REQUIRE(theirs.numberOfRuleBlocks() == ours.rule_blocks.size());
  for (std::size_t b = 0; b < ours.rule_blocks.size(); ++b) {
    const fuzzy::RuleBlock& ob = ours.rule_blocks[b];
    const fl::RuleBlock* fb = theirs.getRuleBlock(b);
    INFO("rule block " << ob.name);
    CHECK(fb->getName() == ob.name);
    CHECK(fb->isEnabled() == ob.enabled);
    CHECK(class_name(fb->getConjunction()) == our_name(ob.conjunction));
    CHECK(class_name(fb->getDisjunction()) == our_name(ob.disjunction));
    CHECK(class_name(fb->getImplication()) == our_name(ob.implication));
    const fl::Activation* activation = fb->getActivation();
    if (!ob.activation) {
      CHECK((activation == nullptr || activation->className() == "General"));
    } else {
      REQUIRE(activation != nullptr);
      CHECK(activation->className() == std::string(fuzzy::name_of(ob.activation->kind)));
      if (const auto* a = dynamic_cast<const fl::Highest*>(activation))
        CHECK(a->getNumberOfRules() == ob.activation->number_of_rules);
      if (const auto* a = dynamic_cast<const fl::Lowest*>(activation))
        CHECK(a->getNumberOfRules() == ob.activation->number_of_rules);
      if (const auto* a = dynamic_cast<const fl::First*>(activation)) {
        CHECK(a->getNumberOfRules() == ob.activation->number_of_rules);
        CHECK(a->getThreshold() == ob.activation->threshold);
      }
      if (const auto* a = dynamic_cast<const fl::Last*>(activation)) {
        CHECK(a->getNumberOfRules() == ob.activation->number_of_rules);
        CHECK(a->getThreshold() == ob.activation->threshold);
      }
      if (const auto* a = dynamic_cast<const fl::Threshold*>(activation)) {
        CHECK(a->comparisonOperator(a->getComparison()) ==
              std::string(fuzzy::name_of(ob.activation->comparison)));
        CHECK(a->getValue() == ob.activation->threshold);
      }
    }
    REQUIRE(fb->numberOfRules() == ob.rules.size());
    for (std::size_t r = 0; r < ob.rules.size(); ++r) {
      const fl::Rule* rule = fb->getRule(r);
      INFO("rule " << rule->getText());
      REQUIRE(rule->isLoaded());
      CHECK(rule->getText() == ob.rules[r].text);
      CHECK(rule->getWeight() == ob.rules[r].weight);
      CHECK(collapse(rule->getAntecedent()->toPostfix()) == our_postfix(ob.rules[r], ours));
      CHECK(collapse(rule->getConsequent()->toString()) == our_consequent(ob.rules[r], ours));
    }
  }
}

// Outputs of two fuzzylite engines on the same random inputs (partly outside the ranges).
void compare_outputs(fl::Engine& a, fl::Engine& b, std::uint32_t seed) {
  std::mt19937 random(seed);
  for (int trial = 0; trial < 200; ++trial) {
    for (std::size_t i = 0; i < a.numberOfInputVariables(); ++i) {
      const fl::InputVariable* v = a.getInputVariable(i);
      std::uniform_real_distribution<double> value(v->getMinimum() - 0.1 * v->range(),
                                                   v->getMaximum() + 0.1 * v->range());
      const double x = value(random);
      a.getInputVariable(i)->setValue(x);
      b.getInputVariable(i)->setValue(x);
    }
    a.process();
    b.process();
    for (std::size_t o = 0; o < a.numberOfOutputVariables(); ++o) {
      // The same engine structure computes the same operations in the same order: equal bits.
      CHECK(fl::Op::str(a.getOutputVariable(o)->getValue(), 17) ==
            fl::Op::str(b.getOutputVariable(o)->getValue(), 17));
    }
  }
}
}  // namespace

TEST_CASE("fuzzylite: our parser and FllImporter read the same structure from every valid FLL file",
          "[fuzzylite]") {
  for (const fs::path& path : valid_fll_files()) {
    SECTION(path.filename().string()) {
      const std::string text = test::read_file(path.string());
      const dsl::LoadResult ours = dsl::parse_rulebase(text, dsl::Format::Fll, path.string());
      INFO(dsl::format(ours.diagnostics));
      REQUIRE(ours.model.has_value());
      const auto theirs = fuzzylite_engine(text);
      compare(*ours.model, *theirs);
    }
  }
}

TEST_CASE("fuzzylite: we read what FllExporter writes, as fuzzylite does", "[fuzzylite]") {
  for (const fs::path& path : valid_fll_files()) {
    SECTION(path.filename().string()) {
      const auto original = fuzzylite_engine(test::read_file(path.string()));
      const std::string exported = fl::FllExporter().toString(original.get());
      const dsl::LoadResult ours = dsl::parse_rulebase(exported, dsl::Format::Fll, "exported.fll");
      INFO(dsl::format(ours.diagnostics) << exported);
      REQUIRE(ours.model.has_value());
      compare(*ours.model, *fuzzylite_engine(exported));
    }
  }
}

TEST_CASE("fuzzylite: files we write from FLL and via JSON load into engines with identical outputs",
          "[fuzzylite]") {
  std::uint32_t seed = 1;
  for (const fs::path& path : valid_fll_files()) {
    SECTION(path.filename().string()) {
      const std::string text = test::read_file(path.string());
      const auto model = dsl::parse_rulebase(text, dsl::Format::Fll, path.string()).model;
      REQUIRE(model);
      const auto json = dsl::write_rulebase(*model, dsl::Format::Json);
      REQUIRE(json.text);
      const auto from_json = dsl::parse_rulebase(*json.text, dsl::Format::Json, "via.json").model;
      REQUIRE(from_json);
      const auto fll = dsl::write_rulebase(*from_json, dsl::Format::Fll);
      REQUIRE(fll.text);
      const auto original = fuzzylite_engine(text);
      const auto rewritten = fuzzylite_engine(*fll.text);
      compare(*from_json, *rewritten);
      compare_outputs(*original, *rewritten, seed++);
    }
  }
}
