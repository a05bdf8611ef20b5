// SPDX-License-Identifier: GPL-3.0-or-later
// .fis writer: [System], [InputN], [OutputN], [Rules] in the order MATLAB's writefis and
// Octave's readfis use. What a .fis file cannot express is refused (a term type without a
// membership function, a rule that mixes `and` and `or`, several rule blocks, ...); settings
// that MATLAB/Octave evaluate their own way (the resolution, the default value, lock-range)
// are written with a warning, since a .fis model evaluates with MATLAB/Octave semantics.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "dsl/detail/fis_mapping.hpp"
#include "dsl/detail/writers.hpp"
#include "fuzzy_engine/names.hpp"

namespace fuzzynav::dsl::detail {
namespace {
using fuzzy::AntecedentNode;

std::string shortest(double value) {
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  (void)error;
  return std::string(buffer, end);
}

std::vector<double> fll_parameters(const fuzzy::TermShape& shape) {
  return std::visit(
      [](const auto& t) -> std::vector<double> {
        using T = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<T, fuzzy::Triangle>)
          return {t.vertex_a, t.vertex_b, t.vertex_c};
        else if constexpr (std::is_same_v<T, fuzzy::Trapezoid>)
          return {t.vertex_a, t.vertex_b, t.vertex_c, t.vertex_d};
        else if constexpr (std::is_same_v<T, fuzzy::Gaussian>)
          return {t.mean, t.standard_deviation};
        else if constexpr (std::is_same_v<T, fuzzy::GaussianProduct>)
          return {t.mean_a, t.standard_deviation_a, t.mean_b, t.standard_deviation_b};
        else if constexpr (std::is_same_v<T, fuzzy::Bell>)
          return {t.center, t.width, t.slope};
        else if constexpr (std::is_same_v<T, fuzzy::Sigmoid>)
          return {t.inflection, t.slope};
        else if constexpr (std::is_same_v<T, fuzzy::SigmoidDifference> ||
                           std::is_same_v<T, fuzzy::SigmoidProduct>)
          return {t.left, t.rising, t.falling, t.right};
        else if constexpr (std::is_same_v<T, fuzzy::SShape> || std::is_same_v<T, fuzzy::ZShape>)
          return {t.start, t.end};
        else if constexpr (std::is_same_v<T, fuzzy::PiShape>)
          return {t.bottom_left, t.top_left, t.top_right, t.bottom_right};
        else if constexpr (std::is_same_v<T, fuzzy::Constant>)
          return {t.value};
        else if constexpr (std::is_same_v<T, fuzzy::Linear>)
          return t.coefficients;
        else
          return {};
      },
      shape);
}

double height_of(const fuzzy::TermShape& shape) {
  return std::visit(
      [](const auto& t) -> double {
        if constexpr (requires { t.height; })
          return t.height;
        else
          return 1.0;
      },
      shape);
}

class FisWriter {
 public:
  explicit FisWriter(const fuzzy::EngineModel& model) : model_(model) {}

  WriteResult run() {
    if (model_.semantics == fuzzy::Semantics::Fuzzylite)
      warn(
          "the model has fuzzylite semantics; a .fis file is evaluated with MATLAB/Octave's (101 points, "
          "trapezoidal centroid), so outputs differ slightly");
    if (!model_.description.empty()) warn("the engine description is not kept (.fis has no field for it)");
    if (!model_.properties_json.empty()) lossy("the model's properties (.fis has no field for them)");
    if (model_.rule_blocks.size() != 1)
      lossy("a .fis file holds exactly one rule block, the model has " +
            std::to_string(model_.rule_blocks.size()));
    const bool sugeno = kind_of_outputs();
    const fuzzy::RuleBlock* block = model_.rule_blocks.empty() ? nullptr : &model_.rule_blocks.front();
    if (block) {
      if (!block->enabled) lossy("rule block '" + block->name + "' is disabled");
      if (block->activation && block->activation->kind != fuzzy::ActivationKind::General)
        lossy("activation " + std::string(fuzzy::name_of(block->activation->kind)) +
              " (.fis activates every rule)");
    }
    std::string rules_text = rules(sugeno);

    out_ << "[System]\n";
    out_ << "Name='" << quoted_text(model_.name, "the engine name") << "'\n";
    out_ << "Type='" << (sugeno ? "sugeno" : "mamdani") << "'\n";
    out_ << "Version=2.0\n";
    out_ << "NumInputs=" << model_.inputs.size() << "\n";
    out_ << "NumOutputs=" << model_.outputs.size() << "\n";
    out_ << "NumRules=" << (block ? block->rules.size() : 0) << "\n";
    out_ << "AndMethod='" << tnorm(block ? block->conjunction : std::nullopt, "min", "conjunction") << "'\n";
    out_ << "OrMethod='" << snorm(block ? block->disjunction : std::nullopt, "max", "disjunction") << "'\n";
    out_ << "ImpMethod='"
         << tnorm(block ? block->implication : std::nullopt, sugeno ? "prod" : "min", "implication") << "'\n";
    out_ << "AggMethod='" << aggregation(sugeno) << "'\n";
    out_ << "DefuzzMethod='" << defuzzifier(sugeno) << "'\n";
    for (std::size_t i = 0; i < model_.inputs.size(); ++i) {
      out_ << "\n[Input" << i + 1 << "]\n";
      variable(model_.inputs[i]);
    }
    for (std::size_t i = 0; i < model_.outputs.size(); ++i) {
      const auto& o = model_.outputs[i];
      if (!std::isnan(o.default_value))
        warn("output '" + o.name + "': the default value " + shortest(o.default_value) +
             " is not kept (MATLAB/Octave give NaN when no rule fires)");
      if (o.lock_previous) warn("output '" + o.name + "': lock-previous is not kept");
      out_ << "\n[Output" << i + 1 << "]\n";
      variable(o);
    }
    out_ << "\n[Rules]\n" << rules_text;
    WriteResult result;
    result.diagnostics = std::move(problems_);
    if (!has_errors(result.diagnostics)) result.text = out_.str();
    return result;
  }

 private:
  // true: Sugeno (every output term Constant or Linear, weighted defuzzifiers).
  bool kind_of_outputs() {
    bool any_sugeno = false, any_mamdani = false;
    for (const auto& o : model_.outputs)
      for (const auto& t : o.terms) {
        const bool ts = std::holds_alternative<fuzzy::Constant>(t.shape) ||
                        std::holds_alternative<fuzzy::Linear>(t.shape);
        (ts ? any_sugeno : any_mamdani) = true;
      }
    if (any_sugeno && any_mamdani)
      lossy(
          "the outputs mix Takagi-Sugeno terms (Constant, Linear) with Mamdani terms; a .fis is one or the "
          "other");
    return any_sugeno && !any_mamdani;
  }

  template <typename Variable>
  void variable(const Variable& v) {
    const std::string kind = std::is_same_v<Variable, fuzzy::InputVariable> ? "input" : "output";
    if (!v.enabled) lossy(kind + " '" + v.name + "' is disabled");
    if (v.lock_range) warn(kind + " '" + v.name + "': lock-range is not kept (MATLAB/Octave do not clamp)");
    if (!v.description.empty()) warn(kind + " '" + v.name + "': the description is not kept");
    out_ << "Name='" << v.name << "'\n";
    out_ << "Range=[" << number(v.minimum) << " " << number(v.maximum) << "]\n";
    out_ << "NumMFs=" << v.terms.size() << "\n";
    for (std::size_t m = 0; m < v.terms.size(); ++m) {
      const fuzzy::Term& t = v.terms[m];
      const std::string_view type = fuzzy::term_type_name(t.shape);
      const FisMembership* mf = fis_membership_for(type);
      if (!mf) {
        lossy("term '" + t.name + "' of '" + v.name + "' is a " + std::string(type) +
              ", which has no .fis membership function");
        continue;
      }
      if (height_of(t.shape) != 1.0)
        lossy("term '" + t.name + "' of '" + v.name + "' has height " + shortest(height_of(t.shape)) +
              " (.fis membership functions have none)");
      const std::vector<double> fll = fll_parameters(t.shape);
      std::vector<double> fis(fll.size());
      if (mf->fis == "linear") {
        fis = fll;
        // MATLAB's linear has the constant last, always: fuzzylite's may leave it out (0).
        if (fis.size() == model_.inputs.size()) fis.push_back(0.0);
      } else {
        for (std::size_t k = 0; k < fll.size(); ++k) fis[mf->order[k]] = fll[k];
      }
      out_ << "MF" << m + 1 << "='" << t.name << "':'" << mf->fis << "',[";
      for (std::size_t k = 0; k < fis.size(); ++k) out_ << (k ? " " : "") << number(fis[k]);
      out_ << "]\n";
    }
  }

  std::string rules(bool sugeno) {
    std::ostringstream text;
    if (model_.rule_blocks.empty()) return {};
    for (const fuzzy::Rule& rule : model_.rule_blocks.front().rules) {
      const std::string shown = rule.text.empty() ? format_rule(rule, model_) : rule.text;
      if (!rule.enabled) {
        lossy("rule '" + shown + "' is disabled");
        continue;
      }
      // One operator throughout (and: 1, or: 2), each input at most once: what a .fis rule says.
      // (Any tree of one operator reads as the same n-ary fold: every .fis norm is associative.)
      bool uses_and = false, uses_or = false;
      for (const AntecedentNode& node : rule.antecedent) {
        uses_and = uses_and || node.kind == AntecedentNode::Kind::And;
        uses_or = uses_or || node.kind == AntecedentNode::Kind::Or;
      }
      if (uses_and && uses_or) {
        lossy("rule '" + shown + "' mixes 'and' and 'or' (a .fis rule has one connective)");
        continue;
      }
      const int connective = uses_or ? 2 : 1;
      std::vector<long long> antecedent(model_.inputs.size(), 0), consequent(model_.outputs.size(), 0);
      bool ok = true;
      std::vector<bool> seen(model_.inputs.size(), false);
      for (const fuzzy::Proposition& p : rule.propositions) {
        if (p.kind == fuzzy::VariableKind::Output) {
          lossy("rule '" + shown + "' tests output variable '" +
                model_.outputs[static_cast<std::size_t>(p.variable)].name +
                "' (fuzzylite's chained inference; a .fis rule tests inputs only)");
          ok = false;
          break;
        }
        const auto v = static_cast<std::size_t>(p.variable);
        if (seen[v]) {
          lossy("rule '" + shown + "' tests '" + model_.inputs[v].name +
                "' twice (a .fis rule has one index per input)");
          ok = false;
          break;
        }
        seen[v] = true;
        if (p.term == fuzzy::kNoTerm) continue;  // `x is any`: don't care
        if (!index(p, shown, antecedent[v])) ok = false;
      }
      if (ok && std::all_of(antecedent.begin(), antecedent.end(), [](long long i) { return i == 0; })) {
        lossy("rule '" + shown + "' tests no input (all 'any')");
        ok = false;
      }
      for (const fuzzy::Proposition& c : rule.consequents) {
        const auto v = static_cast<std::size_t>(c.variable);
        if (consequent[v] != 0) {
          lossy("rule '" + shown + "' concludes '" + model_.outputs[v].name + "' twice");
          ok = false;
          continue;
        }
        if (!c.hedges.empty() && model_.semantics == fuzzy::Semantics::Fuzzylite) {
          // fuzzylite applies a consequent hedge to the activation degree; .fis complements the set.
          lossy("rule '" + shown +
                "': a hedge in a consequent means another thing in a .fis file (the complement "
                "of the output set, not of the activation degree)");
          ok = false;
          continue;
        }
        if (!index(c, shown, consequent[v])) ok = false;
      }
      if (!ok) continue;
      for (std::size_t i = 0; i < antecedent.size(); ++i) text << (i ? " " : "") << antecedent[i];
      text << ",";
      for (long long c : consequent) text << " " << c;
      text << " (" << number(rule.weight) << ") : " << connective << "\n";
    }
    (void)sugeno;
    return text.str();
  }

  // A proposition as a signed 1-based index; only `not` can be written (as a minus sign).
  bool index(const fuzzy::Proposition& p, const std::string& rule, long long& out) {
    if (p.hedges.size() > 1 || (p.hedges.size() == 1 && p.hedges.front() != fuzzy::Hedge::Not)) {
      lossy("rule '" + rule + "' uses a hedge other than 'not' (.fis has only 'not', as a negative index)");
      return false;
    }
    out = (p.term + 1) * (p.hedges.empty() ? 1 : -1);
    return true;
  }

  std::string tnorm(const std::optional<fuzzy::TNorm>& norm, const char* fallback, const char* what) {
    if (!norm) return fallback;  // absent: unused by the rules (checked when read), any name will do
    const auto name = fis_name_of(*norm);
    if (!name) lossy(std::string(what) + " " + std::string(fuzzy::name_of(*norm)) + " has no .fis name");
    return name ? std::string(*name) : std::string();
  }
  std::string snorm(const std::optional<fuzzy::SNorm>& norm, const char* fallback, const char* what) {
    if (!norm) return fallback;
    const auto name = fis_name_of(*norm);
    if (!name) lossy(std::string(what) + " " + std::string(fuzzy::name_of(*norm)) + " has no .fis name");
    return name ? std::string(*name) : std::string();
  }

  // .fis has one aggregation and one defuzzification method for all outputs.
  std::string aggregation(bool sugeno) {
    std::optional<fuzzy::SNorm> common;
    for (std::size_t i = 0; i < model_.outputs.size(); ++i) {
      const auto& a = model_.outputs[i].aggregation;
      if (i == 0)
        common = a;
      else if (a != common)
        lossy("the outputs have different aggregation operators (.fis has one AggMethod)");
    }
    return snorm(common, sugeno ? "sum" : "max", "aggregation");
  }
  std::string defuzzifier(bool sugeno) {
    std::optional<fuzzy::Defuzzifier> common;
    for (std::size_t i = 0; i < model_.outputs.size(); ++i) {
      const auto& d = model_.outputs[i].defuzzifier;
      if (!d) {
        lossy("output '" + model_.outputs[i].name + "' has no defuzzifier");
        continue;
      }
      if (!common)
        common = d;
      else if (d->kind != common->kind)
        lossy("the outputs have different defuzzifiers (.fis has one DefuzzMethod)");
    }
    if (!common) return sugeno ? "wtaver" : "centroid";
    const bool weighted = common->kind == fuzzy::DefuzzifierKind::WeightedAverage ||
                          common->kind == fuzzy::DefuzzifierKind::WeightedSum;
    if (weighted != sugeno)
      lossy(std::string("defuzzifier ") + std::string(fuzzy::name_of(common->kind)) + " with " +
            (sugeno ? "Takagi-Sugeno" : "Mamdani") + " terms");
    if (weighted && common->weighted_type == fuzzy::WeightedType::Tsukamoto)
      lossy("the Tsukamoto weighted type (.fis has none)");
    if (!weighted && common->resolution != kMatlabPoints)
      warn("resolution " + std::to_string(common->resolution) + " is not kept (MATLAB/Octave use " +
           std::to_string(kMatlabPoints) + " points)");
    return std::string(fis_name_of(common->kind));
  }

  std::string quoted_text(const std::string& text, const char* what) {
    if (text.find_first_of("'\n\r") != std::string::npos)
      lossy(std::string(what) + " contains a quote or a line break");
    return text;
  }
  std::string number(double value) {
    if (!std::isfinite(value)) lossy("a number is not finite (" + shortest(value) + ")");
    return shortest(value);
  }
  void lossy(std::string message) {
    problems_.push_back(
        model_diagnostic(Severity::Error, "cannot write .fis without loss: " + std::move(message)));
  }
  void warn(std::string message) {
    problems_.push_back(model_diagnostic(Severity::Warning, "in .fis: " + std::move(message)));
  }

  const fuzzy::EngineModel& model_;
  std::ostringstream out_;
  std::vector<Diagnostic> problems_;
};
}  // namespace

WriteResult write_fis(const fuzzy::EngineModel& model) { return FisWriter(model).run(); }

}  // namespace fuzzynav::dsl::detail
