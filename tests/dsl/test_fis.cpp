// SPDX-License-Identifier: GPL-3.0-or-later
// MATLAB/Octave .fis files: import (structure, membership functions against Octave's evalmf),
// round trips, the writer's refusals, and the golden evalfis outputs of Octave's
// fuzzy-logic-toolkit 0.4.6 (tests/dsl/data/fis/, generated once by generate.sh).
//
// The engine does not implement Semantics::Matlab yet, so the golden outputs are checked here
// against `octave_reference`: a direct, slow transcription of what evalfis computes (from the
// toolkit's documented algorithm), run on the model our reader produced. It proves the import
// and pins down, executably, what the engine's MATLAB semantics must do (docs/rulebase-fis.md).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "dsl/detail/membership.hpp"
#include "dsl/rulebase.hpp"
#include "fuzzy_engine/names.hpp"
#include "model_compare.hpp"

namespace {
using namespace fuzzynav;
using fuzzy::AntecedentNode;
namespace fs = std::filesystem;

const std::string kData = std::string(FUZZYNAV_SOURCE_DIR) + "/tests/dsl/data/fis/";

fuzzy::EngineModel load(const std::string& name) {
  const auto result = dsl::load_rulebase(kData + name + ".fis");
  INFO(dsl::format(result.diagnostics));
  REQUIRE(result.model.has_value());
  return *result.model;
}

std::vector<std::string> fis_names() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kData))
    if (entry.path().extension() == ".fis") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};
Csv read_csv(const std::string& path) {
  std::istringstream in(test::read_file(path));
  Csv csv;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream cells_in(line);
    std::string cell;
    while (std::getline(cells_in, cell, ',')) cells.push_back(cell);
    if (first)
      csv.header = cells;
    else
      csv.rows.push_back(cells);
    first = false;
  }
  return csv;
}

// ---- a transcription of evalfis (Octave fuzzy-logic-toolkit 0.4.6) --------------------------
double tnorm(fuzzy::TNorm norm, double a, double b) {
  using fuzzy::TNorm;
  switch (norm) {
    case TNorm::Minimum:
      return std::min(a, b);
    case TNorm::AlgebraicProduct:
      return a * b;
    case TNorm::BoundedDifference:
      return std::max(0.0, a + b - 1.0);
    case TNorm::DrasticProduct:
      return std::max(a, b) == 1.0 ? std::min(a, b) : 0.0;
    case TNorm::EinsteinProduct:
      return a * b / (2.0 - (a + b - a * b));
    case TNorm::HamacherProduct:
      return a + b == a * b ? 0.0 : a * b / (a + b - a * b);
    case TNorm::NilpotentMinimum:
      return a + b > 1.0 ? std::min(a, b) : 0.0;
  }
  return 0;
}
double snorm(fuzzy::SNorm norm, double a, double b) {
  using fuzzy::SNorm;
  switch (norm) {
    case SNorm::Maximum:
      return std::max(a, b);
    case SNorm::AlgebraicSum:
      return a + b - a * b;
    case SNorm::BoundedSum:
      return std::min(1.0, a + b);
    case SNorm::DrasticSum:
      return std::min(a, b) == 0.0 ? std::max(a, b) : 1.0;
    case SNorm::EinsteinSum:
      return (a + b) / (1.0 + a * b);
    case SNorm::HamacherSum:
      return a * b == 1.0 ? 1.0 : (a + b - 2.0 * a * b) / (1.0 - a * b);
    case SNorm::UnboundedSum:
      return a + b;
    default:
      return 0;
  }
}

// The toolkit's n-ary forms (its *_of_vector / vector_arg functions, and Octave's min, max,
// prod, sum): folds from the identity, except the drastic ones, which are closed forms
// (drastic_product of [0.5 0.5 1] is 0.5, where a pairwise fold gives 0). The rounding of a
// fold from the identity (1 + mu - 1 for bounded_difference) decides ties that the maximum-
// based defuzzifiers see, so it is reproduced as written.
double tnorm_nary(fuzzy::TNorm norm, const std::vector<double>& values) {
  using fuzzy::TNorm;
  if (norm == TNorm::Minimum)
    return values.empty() ? INFINITY : *std::min_element(values.begin(), values.end());
  if (norm == TNorm::DrasticProduct) {
    if (values.empty()) return 1.0;
    return *std::max_element(values.begin(), values.end()) == 1.0
               ? *std::min_element(values.begin(), values.end())
               : 0.0;
  }
  double x = 1.0;
  for (double y : values) x = norm == TNorm::HamacherProduct && x == 0 && y == 0 ? 0.0 : tnorm(norm, x, y);
  return x;
}
double snorm_nary(fuzzy::SNorm norm, const std::vector<double>& values) {
  using fuzzy::SNorm;
  if (norm == SNorm::Maximum)
    return values.empty() ? -INFINITY : *std::max_element(values.begin(), values.end());
  if (norm == SNorm::DrasticSum) {
    if (values.empty()) return 0.0;
    return *std::min_element(values.begin(), values.end()) == 0.0
               ? *std::max_element(values.begin(), values.end())
               : 1.0;
  }
  double x = 0.0;
  for (double y : values) x = norm == SNorm::HamacherSum && x == 1 && y == 1 ? 1.0 : snorm(norm, x, y);
  return x;
}

// Octave's dsigmf is max(0, min(1, f1 - f2)); fuzzylite's SigmoidDifference is |f1 - f2|.
double octave_membership(const fuzzy::TermShape& shape, double x) {
  if (const auto* d = std::get_if<fuzzy::SigmoidDifference>(&shape)) {
    const double f1 = 1.0 / (1.0 + std::exp(-d->rising * (x - d->left)));
    const double f2 = 1.0 / (1.0 + std::exp(-d->falling * (x - d->right)));
    return std::clamp(f1 - f2, 0.0, 1.0);
  }
  return dsl::detail::membership(shape, x);
}

// linspace(a, b, n) as Octave computes it (a + i*delta, the last point exactly b).
std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  const double delta = (b - a) / (n - 1);
  for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = a + i * delta;
  x.back() = b;
  return x;
}
double trapz(const std::vector<double>& x, const std::vector<double>& y) {
  double area = 0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) area += (x[i + 1] - x[i]) * (y[i] + y[i + 1]) / 2.0;
  return area;
}

double defuzzify(fuzzy::DefuzzifierKind kind, const std::vector<double>& x, const std::vector<double>& y) {
  using fuzzy::DefuzzifierKind;
  const double max_y = *std::max_element(y.begin(), y.end());
  switch (kind) {
    case DefuzzifierKind::Centroid: {
      std::vector<double> xy(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) xy[i] = x[i] * y[i];
      return trapz(x, xy) / trapz(x, y);
    }
    case DefuzzifierKind::Bisector: {
      // The toolkit's bisector returns the index (1-based) of the sample where the area is
      // halved, not its x (MATLAB returns x): reproduced as it is.
      const double half = trapz(x, y) / 2.0;
      const int n = static_cast<int>(x.size());
      int lower = 1, upper = n, midpoint = 0;
      for (int count = 1; lower <= upper && count < n; ++count) {
        midpoint = static_cast<int>(std::round((lower + upper) / 2.0));
        std::vector<double> left(y.size(), 0.0);
        for (int i = 0; i < midpoint; ++i) left[static_cast<std::size_t>(i)] = y[static_cast<std::size_t>(i)];
        if (trapz(x, left) - half > 0)
          upper = midpoint;
        else
          lower = midpoint;
      }
      return midpoint;
    }
    case DefuzzifierKind::MeanOfMaximum: {
      double sum = 0, n = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        if (y[i] == max_y) sum += x[i], n += 1;
      return sum / n;
    }
    case DefuzzifierKind::SmallestOfMaximum:
    case DefuzzifierKind::LargestOfMaximum: {
      double best = kind == DefuzzifierKind::SmallestOfMaximum ? INFINITY : -INFINITY;
      for (std::size_t i = 0; i < x.size(); ++i)
        if (y[i] == max_y)
          best = kind == DefuzzifierKind::SmallestOfMaximum ? std::min(best, x[i]) : std::max(best, x[i]);
      return best;
    }
    default:
      return NAN;
  }
}

std::vector<double> octave_reference(const fuzzy::EngineModel& model, const std::vector<double>& inputs) {
  const fuzzy::RuleBlock& block = model.rule_blocks.at(0);
  // Firing strength: weight * the connective over the tested inputs, folded from its identity.
  std::vector<double> firing;
  for (const fuzzy::Rule& rule : block.rules) {
    const bool uses_or =
        std::any_of(rule.antecedent.begin(), rule.antecedent.end(),
                    [](const AntecedentNode& n) { return n.kind == AntecedentNode::Kind::Or; });
    const fuzzy::SNorm or_norm = block.disjunction.value_or(fuzzy::SNorm::Maximum);
    const fuzzy::TNorm and_norm = block.conjunction.value_or(fuzzy::TNorm::Minimum);
    std::vector<double> mus;  // in input order, as the propositions are
    for (const fuzzy::Proposition& p : rule.propositions) {
      const auto& variable = model.inputs.at(static_cast<std::size_t>(p.variable));
      double mu = octave_membership(variable.terms.at(static_cast<std::size_t>(p.term)).shape,
                                    inputs.at(static_cast<std::size_t>(p.variable)));
      if (!p.hedges.empty()) mu = 1.0 - mu;  // only `not` comes from a .fis file
      mus.push_back(mu);
    }
    firing.push_back(rule.weight * (uses_or ? snorm_nary(or_norm, mus) : tnorm_nary(and_norm, mus)));
  }
  std::vector<double> outputs;
  for (std::size_t o = 0; o < model.outputs.size(); ++o) {
    const fuzzy::OutputVariable& out = model.outputs[o];
    const bool sugeno = out.defuzzifier->kind == fuzzy::DefuzzifierKind::WeightedAverage ||
                        out.defuzzifier->kind == fuzzy::DefuzzifierKind::WeightedSum;
    if (!sugeno) {
      // Each rule's implied set sampled on `resolution` points (0 where it does not fire or
      // does not conclude this output), aggregated over all rules with the n-ary form.
      const std::vector<double> x = linspace(out.minimum, out.maximum, out.defuzzifier->resolution);
      std::vector<std::vector<double>> implied(block.rules.size(), std::vector<double>(x.size(), 0.0));
      for (std::size_t r = 0; r < block.rules.size(); ++r) {
        if (firing[r] == 0) continue;
        for (const fuzzy::Proposition& c : block.rules[r].consequents) {
          if (static_cast<std::size_t>(c.variable) != o) continue;
          for (std::size_t i = 0; i < x.size(); ++i) {
            double mu = octave_membership(out.terms.at(static_cast<std::size_t>(c.term)).shape, x[i]);
            if (!c.hedges.empty()) mu = 1.0 - mu;  // MATLAB's NOT complements the output set
            implied[r][i] = tnorm(*block.implication, firing[r], mu);
          }
        }
      }
      std::vector<double> aggregated(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) {
        std::vector<double> column;
        for (const auto& rule_set : implied) column.push_back(rule_set[i]);
        aggregated[i] = snorm_nary(*out.aggregation, column);
      }
      outputs.push_back(defuzzify(out.defuzzifier->kind, x, aggregated));
      continue;
    }
    // Sugeno: a singleton per rule at the term's value, of height the firing strength (NOT:
    // 1 - strength); singletons at the same place merge with the aggregation method.
    std::vector<std::pair<double, double>> singletons;
    for (std::size_t r = 0; r < block.rules.size(); ++r) {
      if (firing[r] == 0) continue;
      for (const fuzzy::Proposition& c : block.rules[r].consequents) {
        if (static_cast<std::size_t>(c.variable) != o) continue;
        const fuzzy::TermShape& shape = out.terms.at(static_cast<std::size_t>(c.term)).shape;
        double location = 0;
        if (const auto* k = std::get_if<fuzzy::Constant>(&shape)) location = k->value;
        if (const auto* l = std::get_if<fuzzy::Linear>(&shape)) {
          for (std::size_t i = 0; i < inputs.size(); ++i) location += l->coefficients.at(i) * inputs[i];
          if (l->coefficients.size() > inputs.size()) location += l->coefficients.back();
        }
        singletons.emplace_back(location, c.hedges.empty() ? firing[r] : 1.0 - firing[r]);
      }
    }
    std::stable_sort(singletons.begin(), singletons.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::pair<double, double>> merged;
    for (const auto& s : singletons) {
      if (!merged.empty() && merged.back().first == s.first)
        merged.back().second = snorm(*out.aggregation, merged.back().second, s.second);
      else
        merged.push_back(s);
    }
    double weighted = 0, weights = 0;
    for (const auto& [location, height] : merged) {
      weighted += height * location;
      weights += height;
    }
    outputs.push_back(out.defuzzifier->kind == fuzzy::DefuzzifierKind::WeightedAverage ? weighted / weights
                                                                                       : weighted);
  }
  return outputs;
}
}  // namespace

TEST_CASE("fis: every test file is read as a MATLAB-semantics model", "[fis]") {
  const auto names = fis_names();
  REQUIRE(names.size() >= 9);
  for (const std::string& name : names) {
    const fuzzy::EngineModel model = load(name);
    CHECK(model.semantics == fuzzy::Semantics::Matlab);
    CHECK(model.name == name);
    CHECK(model.rule_blocks.size() == 1);
  }
}

TEST_CASE("fis: membership functions, methods and rules map onto the model", "[fis]") {
  const fuzzy::EngineModel m = load("mamdani_mfs");
  REQUIRE(m.inputs.size() == 3);
  const auto& a = m.inputs[0];
  CHECK(a.name == "a");
  CHECK((a.minimum == 0 && a.maximum == 10));
  const auto gauss = std::get<fuzzy::Gaussian>(a.terms.at(2).shape);  // gaussmf [sigma c] = [1.2 7.5]
  CHECK((gauss.mean == 7.5 && gauss.standard_deviation == 1.2));
  const auto gauss2 = std::get<fuzzy::GaussianProduct>(a.terms.at(3).shape);  // gauss2mf [0.8 4 1.5 6]
  CHECK((gauss2.mean_a == 4 && gauss2.standard_deviation_a == 0.8 && gauss2.mean_b == 6 &&
         gauss2.standard_deviation_b == 1.5));
  const auto bell = std::get<fuzzy::Bell>(m.inputs[1].terms.at(0).shape);  // gbellmf [a b c] = [2 3 -2]
  CHECK((bell.center == -2 && bell.width == 2 && bell.slope == 3));
  const auto sigmoid = std::get<fuzzy::Sigmoid>(m.inputs[1].terms.at(1).shape);  // sigmf [a c] = [2 1]
  CHECK((sigmoid.inflection == 1 && sigmoid.slope == 2));
  CHECK(std::holds_alternative<fuzzy::PiShape>(m.inputs[2].terms.at(2).shape));
  const auto& y = m.outputs.at(0);
  CHECK(y.aggregation == fuzzy::SNorm::Maximum);
  CHECK(y.defuzzifier->kind == fuzzy::DefuzzifierKind::Centroid);
  CHECK(y.defuzzifier->resolution == 101);  // evalfis's points
  const auto& block = m.rule_blocks[0];
  CHECK(block.conjunction == fuzzy::TNorm::Minimum);
  CHECK(block.disjunction == fuzzy::SNorm::Maximum);
  CHECK(block.implication == fuzzy::TNorm::Minimum);
  // `3 -2 1, 3 2 (1) : 1`
  CHECK(block.rules.at(2).text ==
        "if a is high and b is not rising and c is up then y is large and z is pos with 1");
  // `4 3 2, 1 -2 (0.6) : 2`
  const fuzzy::Rule& r = block.rules.at(3);
  CHECK(r.weight == 0.6);
  CHECK(r.antecedent.back().kind == AntecedentNode::Kind::Or);
  CHECK(r.consequents.at(1).hedges == std::vector<fuzzy::Hedge>{fuzzy::Hedge::Not});
  // `0 2 -3, ...`: input a is "don't care", not in the rule.
  CHECK(block.rules.at(5).propositions.size() == 2);

  const fuzzy::EngineModel s = load("sugeno_wtaver");
  CHECK(s.outputs[0].defuzzifier->kind == fuzzy::DefuzzifierKind::WeightedAverage);
  CHECK(s.outputs[0].defuzzifier->weighted_type == fuzzy::WeightedType::TakagiSugeno);
  CHECK(std::get<fuzzy::Linear>(s.outputs[0].terms.at(1).shape).coefficients ==
        std::vector<double>{2, -1, 0.5});
  CHECK(load("mamdani_einstein").rule_blocks[0].disjunction == fuzzy::SNorm::EinsteinSum);
  CHECK(load("mamdani_prod_sum").outputs[0].aggregation == fuzzy::SNorm::UnboundedSum);
}

TEST_CASE("fis: mapped membership functions equal Octave's evalmf", "[fis]") {
  for (const std::string& name : fis_names()) {
    SECTION(name) {
      const fuzzy::EngineModel model = load(name);
      const Csv csv = read_csv(kData + name + ".mf.csv");
      REQUIRE(!csv.rows.empty());
      for (const auto& row : csv.rows) {
        const fuzzy::TermShape* shape = nullptr;
        for (const auto& v : model.inputs)
          if (v.name == row[0]) shape = &v.terms.at(std::stoul(row[1]) - 1).shape;
        for (const auto& v : model.outputs)
          if (v.name == row[0]) shape = &v.terms.at(std::stoul(row[1]) - 1).shape;
        REQUIRE(shape != nullptr);
        const double x = std::stod(row[2]), mu = std::stod(row[3]);
        INFO(name << ": " << row[0] << " MF" << row[1] << " at x = " << x);
        // Same closed forms in double precision, evaluated in another order: 1e-12 of a degree.
        CHECK(octave_membership(*shape, x) == Approx(mu).margin(1e-12));
      }
    }
  }
}

TEST_CASE("fis: Octave's evalfis outputs are what MATLAB semantics give on the imported model", "[fis]") {
  for (const std::string& name : fis_names()) {
    SECTION(name) {
      const fuzzy::EngineModel model = load(name);
      const Csv csv = read_csv(kData + name + ".evalfis.csv");
      REQUIRE(csv.header.size() == model.inputs.size() + model.outputs.size());
      for (std::size_t i = 0; i < model.inputs.size(); ++i) CHECK(csv.header[i] == model.inputs[i].name);
      REQUIRE(csv.rows.size() >= 49);
      for (const auto& row : csv.rows) {
        std::vector<double> inputs;
        for (std::size_t i = 0; i < model.inputs.size(); ++i) inputs.push_back(std::stod(row[i]));
        const std::vector<double> outputs = octave_reference(model, inputs);
        for (std::size_t o = 0; o < outputs.size(); ++o) {
          const double expected = std::stod(row[model.inputs.size() + o]);
          INFO(name << " row " << row[0] << "," << row[1] << " output " << model.outputs[o].name);
          // The same operations in another order (Octave vectorizes trapz and the sums): measured
          // differences are at most 1.7e-16 of the output range; 1e-12 leaves room, and still
          // catches any difference of method, points or formula.
          CHECK(outputs[o] ==
                Approx(expected).margin(1e-12 * (model.outputs[o].maximum - model.outputs[o].minimum)));
        }
      }
    }
  }
}

TEST_CASE("fis: .fis -> model -> .fis, -> JSON and -> FLL keep the model", "[fis]") {
  for (const std::string& name : fis_names()) {
    SECTION(name) {
      const fuzzy::EngineModel original = load(name);
      for (dsl::Format format : {dsl::Format::Fis, dsl::Format::Json, dsl::Format::Fll}) {
        const dsl::WriteResult written = dsl::write_rulebase(original, format);
        INFO(dsl::format(written.diagnostics));
        REQUIRE(written.text.has_value());
        CHECK_FALSE(dsl::has_errors(written.diagnostics));
        const auto back = dsl::parse_rulebase(*written.text, format, "back");
        INFO(dsl::format(back.diagnostics) << *written.text);
        REQUIRE(back.model.has_value());
        CHECK(test::model_difference(original, *back.model) == "");
      }
    }
  }
}

TEST_CASE("fis: what a .fis file cannot express is refused, naming it", "[fis]") {
  const auto refusal = [](const std::string& file) {
    const auto loaded =
        dsl::load_rulebase(std::string(FUZZYNAV_SOURCE_DIR) + "/tests/dsl/data/valid/" + file);
    REQUIRE(loaded.model);
    const dsl::WriteResult fis = dsl::write_rulebase(*loaded.model, dsl::Format::Fis);
    CHECK_FALSE(fis.text.has_value());
    return dsl::format(fis.diagnostics);
  };
  CHECK_THAT(refusal("fuzzylite_style.fll"),
             Catch::Contains(
                 "cannot write .fis without loss: term 'left' of 'obstacle' is a Ramp, which has no .fis "
                 "membership function"));
  CHECK_THAT(refusal("activations.fll"),
             Catch::Contains("a .fis file holds exactly one rule block, the model has 9"));
  const std::string hedges = refusal("hedges_and_precedence.fll");
  CHECK_THAT(hedges, Catch::Contains("mixes 'and' and 'or'"));
  CHECK_THAT(hedges, Catch::Contains("uses a hedge other than 'not'"));
  CHECK_THAT(hedges, Catch::Contains("a hedge in a consequent means another thing in a .fis file"));
  CHECK_THAT(refusal("all_terms.fll"),
             Catch::Contains("has height 0.5 (.fis membership functions have none)"));
}

TEST_CASE(
    "fis: the navigator's FLL rulebase converts to .fis, warning about what MATLAB evaluates its own way",
    "[fis]") {
  const auto fll = dsl::load_rulebase(std::string(FUZZYNAV_SOURCE_DIR) + "/rulebases/rodic_mester.fll");
  REQUIRE(fll.model);
  const dsl::WriteResult fis = dsl::write_rulebase(*fll.model, dsl::Format::Fis);
  INFO(dsl::format(fis.diagnostics));
  REQUIRE(fis.text.has_value());
  const std::string warnings = dsl::format(fis.diagnostics);
  CHECK_THAT(warnings, Catch::Contains("warning: in .fis: the model has fuzzylite semantics"));
  CHECK_THAT(warnings, Catch::Contains("lock-range is not kept"));
  CHECK_THAT(warnings, Catch::Contains("resolution 100 is not kept (MATLAB/Octave use 101 points)"));
  const auto back = dsl::parse_rulebase(*fis.text, dsl::Format::Fis, "navigator.fis");
  INFO(dsl::format(back.diagnostics) << *fis.text);
  REQUIRE(back.model.has_value());
  // The same membership functions and rules; the settings .fis has no field for are its own.
  fuzzy::EngineModel expected = *fll.model;
  expected.semantics = fuzzy::Semantics::Matlab;
  expected.description.clear();
  for (auto& v : expected.inputs) v.description.clear(), v.lock_range = false;
  for (auto& v : expected.outputs) {
    v.description.clear();
    v.lock_range = false;
    v.default_value = NAN;
    v.defuzzifier->resolution = 101;
  }
  expected.rule_blocks[0].name.clear();
  expected.rule_blocks[0].description.clear();
  expected.rule_blocks[0].activation.reset();
  CHECK(test::model_difference(expected, *back.model, /*compare_rule_text=*/false) == "");
}
