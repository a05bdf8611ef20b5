// SPDX-License-Identifier: GPL-3.0-or-later
// FCL writer: the layout of fuzzylite 6's FclExporter (IEC 61131-7 blocks, fuzzylite's term
// names, point lists for Discrete terms, numbers for Constant terms), so that fuzzylite's
// FclImporter reads the file into the same engine; numbers keep every digit they need, rules
// end with ';'. What FCL has no keyword for is written as a fuzzynav directive comment
// (`//@resolution: 200`), which fuzzylite skips: the writer warns that fuzzylite then reads the
// default. What neither can hold is refused, naming it (docs/rulebase-fcl.md).
#include <nlohmann/json.hpp>
#include <sstream>
#include <variant>

#include "dsl/detail/numbers.hpp"
#include "dsl/detail/writers.hpp"
#include "fuzzy_engine/names.hpp"

namespace fuzzynav::dsl::detail {
namespace {

std::string tnorm_name(std::optional<fuzzy::TNorm> norm) {
  if (!norm) return "NONE";
  switch (*norm) {
    case fuzzy::TNorm::Minimum:
      return "MIN";
    case fuzzy::TNorm::AlgebraicProduct:
      return "PROD";
    case fuzzy::TNorm::BoundedDifference:
      return "BDIF";
    case fuzzy::TNorm::DrasticProduct:
      return "DPROD";
    case fuzzy::TNorm::EinsteinProduct:
      return "EPROD";
    case fuzzy::TNorm::HamacherProduct:
      return "HPROD";
    case fuzzy::TNorm::NilpotentMinimum:
      return "NMIN";
  }
  return "NONE";
}

std::string snorm_name(std::optional<fuzzy::SNorm> norm) {
  if (!norm) return "NONE";
  switch (*norm) {
    case fuzzy::SNorm::Maximum:
      return "MAX";
    case fuzzy::SNorm::AlgebraicSum:
      return "ASUM";
    case fuzzy::SNorm::BoundedSum:
      return "BSUM";
    case fuzzy::SNorm::DrasticSum:
      return "DSUM";
    case fuzzy::SNorm::EinsteinSum:
      return "ESUM";
    case fuzzy::SNorm::HamacherSum:
      return "HSUM";
    case fuzzy::SNorm::NilpotentMaximum:
      return "NMAX";
    case fuzzy::SNorm::NormalizedSum:
      return "NSUM";
    case fuzzy::SNorm::UnboundedSum:
      return "UnboundedSum";  // no IEC name: fuzzylite's class name, which its importer reads
  }
  return "NONE";
}

std::string method_name(const fuzzy::Defuzzifier& d) {
  switch (d.kind) {
    case fuzzy::DefuzzifierKind::Centroid:
      return "COG";
    case fuzzy::DefuzzifierKind::Bisector:
      return "COA";
    case fuzzy::DefuzzifierKind::SmallestOfMaximum:
      return "LM";
    case fuzzy::DefuzzifierKind::LargestOfMaximum:
      return "RM";
    case fuzzy::DefuzzifierKind::MeanOfMaximum:
      return "MM";
    case fuzzy::DefuzzifierKind::WeightedAverage:
      return "COGS";
    case fuzzy::DefuzzifierKind::WeightedSum:
      return "COGSS";
  }
  return "NONE";
}

class FclWriter {
 public:
  explicit FclWriter(const fuzzy::EngineModel& model) : model_(model) {}

  WriteResult run() {
    if (model_.semantics == fuzzy::Semantics::Matlab) {
      out_ << "//@semantics: matlab\n";
      warn(
          "the model has MATLAB/Octave semantics (kept as //@semantics: matlab); fuzzylite reads the FCL "
          "file with its own");
    }
    if (!model_.properties_json.empty()) {
      const auto json = nlohmann::ordered_json::parse(model_.properties_json, nullptr, false);
      if (json.is_discarded() || !json.is_object())
        lossy("the model's properties are not a JSON object");
      else
        out_ << "//@properties: "
             << json.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
    }
    out_ << "FUNCTION_BLOCK " << line_text(model_.name, "the engine name") << "\n";
    if (!model_.description.empty())
      out_ << "//@description: " << directive_text(model_.description, "the engine description") << "\n";
    out_ << "\nVAR_INPUT\n";
    for (const auto& v : model_.inputs) out_ << "  " << name(v.name) << ": REAL;\n";
    out_ << "END_VAR\n\nVAR_OUTPUT\n";
    for (const auto& v : model_.outputs) out_ << "  " << name(v.name) << ": REAL;\n";
    out_ << "END_VAR\n\n";
    for (const auto& v : model_.inputs) input(v);
    for (const auto& v : model_.outputs) output(v);
    for (std::size_t b = 0; b < model_.rule_blocks.size(); ++b) rule_block(model_.rule_blocks[b], b);
    out_ << "END_FUNCTION_BLOCK\n";
    WriteResult result;
    result.diagnostics = std::move(problems_);
    bool failed = false;
    for (const auto& d : result.diagnostics) failed = failed || d.severity == Severity::Error;
    if (!failed) result.text = out_.str();
    return result;
  }

 private:
  void input(const fuzzy::InputVariable& v) {
    out_ << "FUZZIFY " << name(v.name) << "\n";
    description(v.description, "input '" + v.name + "'");
    if (!v.enabled) out_ << "  ENABLED : FALSE;\n";
    out_ << "  RANGE := (" << number(v.minimum) << " .. " << number(v.maximum) << ");\n";
    if (v.lock_range) {
      out_ << "  //@lock-range: true\n";
      warn("input '" + v.name +
           "': lock-range is written as //@lock-range (FCL locks outputs only; fuzzylite "
           "would not clamp the input)");
    }
    terms(v.terms);
    out_ << "END_FUZZIFY\n\n";
  }

  void output(const fuzzy::OutputVariable& v) {
    out_ << "DEFUZZIFY " << name(v.name) << "\n";
    description(v.description, "output '" + v.name + "'");
    if (!v.enabled) out_ << "  ENABLED : FALSE;\n";
    out_ << "  RANGE := (" << number(v.minimum) << " .. " << number(v.maximum) << ");\n";
    terms(v.terms);
    if (v.defuzzifier) {
      out_ << "  METHOD : " << method_name(*v.defuzzifier) << ";\n";
      const bool weighted = v.defuzzifier->kind == fuzzy::DefuzzifierKind::WeightedAverage ||
                            v.defuzzifier->kind == fuzzy::DefuzzifierKind::WeightedSum;
      if (!weighted && v.defuzzifier->resolution != 100) {
        out_ << "  //@resolution: " << v.defuzzifier->resolution << "\n";
        warn("output '" + v.name + "': the resolution " + std::to_string(v.defuzzifier->resolution) +
             " is written as //@resolution (FCL has none; fuzzylite's FclImporter would use 100)");
      }
      if (weighted && v.defuzzifier->weighted_type != fuzzy::WeightedType::Automatic) {
        out_ << "  //@weighted: " << fuzzy::name_of(v.defuzzifier->weighted_type) << "\n";
        warn("output '" + v.name + "': the weighted type " +
             std::string(fuzzy::name_of(v.defuzzifier->weighted_type)) +
             " is written as //@weighted (fuzzylite's FclImporter would use Automatic)");
      }
    } else {
      out_ << "  METHOD : NONE;\n";
    }
    if (v.aggregation) out_ << "  ACCU : " << snorm_name(v.aggregation) << ";\n";
    out_ << "  DEFAULT := " << (std::isnan(v.default_value) ? std::string("nan") : number(v.default_value))
         << (v.lock_previous ? " | NC" : "") << ";\n";
    // fuzzylite's FclImporter sets both locks from a LOCK statement: name both.
    if (v.lock_range) out_ << (v.lock_previous ? "  LOCK : PREVIOUS | RANGE;\n" : "  LOCK : RANGE;\n");
    out_ << "END_DEFUZZIFY\n\n";
  }

  void terms(const std::vector<fuzzy::Term>& terms) {
    for (const fuzzy::Term& t : terms) {
      out_ << "  TERM " << name(t.name) << " := ";
      if (const auto* c = std::get_if<fuzzy::Constant>(&t.shape)) {
        out_ << number(c->value);
      } else if (const auto* d = std::get_if<fuzzy::Discrete>(&t.shape); d && d->height == 1.0) {
        for (std::size_t i = 0; i < d->points.size(); ++i)
          out_ << (i ? " " : "") << "(" << number(d->points[i].first) << ", " << number(d->points[i].second)
               << ")";
      } else if (const auto* f = std::get_if<fuzzy::Function>(&t.shape)) {
        if (f->formula.find_first_of(";#\n\r") != std::string::npos ||
            f->formula.find("//") != std::string::npos)
          lossy("the formula of term '" + t.name +
                "' has a ';', '#', '//' or a line break, which FCL cannot keep");
        out_ << "Function " << f->formula;
        if (f->formula.find(" and ") != std::string::npos || f->formula.find(" or ") != std::string::npos)
          warn("term '" + t.name +
               "': fuzzylite's FclImporter removes the blanks of a formula, so it cannot read "
               "its 'and'/'or' (fuzzynav reads them)");
      } else {
        out_ << fuzzy::term_type_name(t.shape);
        for (double p : parameters(t.shape)) out_ << " " << number(p);
      }
      out_ << ";\n";
    }
  }

  // fuzzylite's order, the height last when it is not 1 (as fuzzylite's Term::parameters()).
  static std::vector<double> parameters(const fuzzy::TermShape& shape) {
    return std::visit(
        [](const auto& t) -> std::vector<double> {
          using T = std::decay_t<decltype(t)>;
          std::vector<double> p;
          if constexpr (std::is_same_v<T, fuzzy::Bell>)
            p = {t.center, t.width, t.slope};
          else if constexpr (std::is_same_v<T, fuzzy::Binary>)
            p = {t.start, t.direction};
          else if constexpr (std::is_same_v<T, fuzzy::Concave>)
            p = {t.inflection, t.end};
          else if constexpr (std::is_same_v<T, fuzzy::Constant>)
            return {t.value};
          else if constexpr (std::is_same_v<T, fuzzy::Cosine>)
            p = {t.center, t.width};
          else if constexpr (std::is_same_v<T, fuzzy::Discrete>) {
            for (const auto& [x, y] : t.points) p.insert(p.end(), {x, y});
          } else if constexpr (std::is_same_v<T, fuzzy::Gaussian>)
            p = {t.mean, t.standard_deviation};
          else if constexpr (std::is_same_v<T, fuzzy::GaussianProduct>)
            p = {t.mean_a, t.standard_deviation_a, t.mean_b, t.standard_deviation_b};
          else if constexpr (std::is_same_v<T, fuzzy::Linear>)
            return t.coefficients;
          else if constexpr (std::is_same_v<T, fuzzy::Function>)
            return {};
          else if constexpr (std::is_same_v<T, fuzzy::PiShape>)
            p = {t.bottom_left, t.top_left, t.top_right, t.bottom_right};
          else if constexpr (std::is_same_v<T, fuzzy::SigmoidDifference> ||
                             std::is_same_v<T, fuzzy::SigmoidProduct>)
            p = {t.left, t.rising, t.falling, t.right};
          else if constexpr (std::is_same_v<T, fuzzy::Sigmoid>)
            p = {t.inflection, t.slope};
          else if constexpr (std::is_same_v<T, fuzzy::Spike>)
            p = {t.center, t.width};
          else if constexpr (std::is_same_v<T, fuzzy::Trapezoid>)
            p = {t.vertex_a, t.vertex_b, t.vertex_c, t.vertex_d};
          else if constexpr (std::is_same_v<T, fuzzy::Triangle>)
            p = {t.vertex_a, t.vertex_b, t.vertex_c};
          else
            p = {t.start, t.end};
          if constexpr (requires { t.height; })
            if (t.height != 1.0) p.push_back(t.height);
          return p;
        },
        shape);
  }

  void rule_block(const fuzzy::RuleBlock& b, std::size_t index) {
    out_ << "RULEBLOCK " << (b.name.empty() ? "" : line_text(b.name, "a rule block name")) << "\n";
    description(b.description, "rule block " + std::to_string(index + 1));
    if (!b.enabled) out_ << "  ENABLED : FALSE;\n";
    if (b.conjunction) out_ << "  AND : " << tnorm_name(b.conjunction) << ";\n";
    if (b.disjunction) out_ << "  OR : " << snorm_name(b.disjunction) << ";\n";
    if (b.implication) out_ << "  ACT : " << tnorm_name(b.implication) << ";\n";
    if (b.activation && b.activation->kind != fuzzy::ActivationKind::General) {
      out_ << "  //@activation: " << activation(*b.activation) << "\n";
      warn("rule block " + std::to_string(index + 1) + ": the activation " +
           std::string(fuzzy::name_of(b.activation->kind)) +
           " is written as //@activation (FCL has none; fuzzylite's FclImporter would use General)");
    }
    for (std::size_t r = 0; r < b.rules.size(); ++r) {
      const fuzzy::Rule& rule = b.rules[r];
      const std::string text = rule_text_for_writing(rule, model_);
      if (!rule.enabled) lossy("rule '" + text + "' is disabled (FCL cannot disable a rule)");
      out_ << "  RULE " << (r + 1) << " : " << line_text(text, "rule '" + text + "'") << ";\n";
    }
    out_ << "END_RULEBLOCK\n\n";
  }

  static std::string activation(const fuzzy::Activation& a) {
    std::string text(fuzzy::name_of(a.kind));
    switch (a.kind) {
      case fuzzy::ActivationKind::First:
      case fuzzy::ActivationKind::Last:
        return text + " " + std::to_string(a.number_of_rules) + " " + format_number(a.threshold);
      case fuzzy::ActivationKind::Highest:
      case fuzzy::ActivationKind::Lowest:
        return text + " " + std::to_string(a.number_of_rules);
      case fuzzy::ActivationKind::Threshold:
        return text + " " + std::string(fuzzy::name_of(a.comparison)) + " " + format_number(a.threshold);
      default:
        return text;
    }
  }

  // A directive runs to the end of its line: only a line break cannot be kept.
  std::string directive_text(const std::string& text, const std::string& what) {
    if (text.find_first_of("\n\r") != std::string::npos)
      lossy(what + " has a line break, which FCL cannot keep");
    return text;
  }
  void description(const std::string& text, const std::string& what) {
    if (!text.empty())
      out_ << "  //@description: " << directive_text(text, "the description of " + what) << "\n";
  }

  std::string number(double value) {
    if (!std::isfinite(value)) {
      lossy("the number " + format_number(value) + " (FCL numbers here are finite)");
      return "0";
    }
    return format_number(value);
  }

  std::string name(const std::string& text) {
    if (text.empty() || text.find_first_of(" \t\n\r;:#()") != std::string::npos)
      lossy("the name '" + text + "' is not an FCL identifier");
    return text;
  }

  std::string line_text(const std::string& text, const std::string& what) {
    if (text.find_first_of(";#\n\r") != std::string::npos || text.find("//") != std::string::npos ||
        text.find("(*") != std::string::npos)
      lossy(what + " has a ';', '#', a comment or a line break, which FCL cannot keep");
    return text;
  }

  void lossy(std::string message) {
    problems_.push_back(
        model_diagnostic(Severity::Error, "cannot write FCL without loss: " + std::move(message)));
  }
  void warn(std::string message) {
    problems_.push_back(model_diagnostic(Severity::Warning, std::move(message)));
  }

  const fuzzy::EngineModel& model_;
  std::ostringstream out_;
  std::vector<Diagnostic> problems_;
};

}  // namespace

WriteResult write_fcl(const fuzzy::EngineModel& model) { return FclWriter(model).run(); }

}  // namespace fuzzynav::dsl::detail
