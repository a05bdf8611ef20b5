// SPDX-License-Identifier: GPL-3.0-or-later
// FLL writer: the layout of fuzzylite 6's FllExporter (same keys, order and indentation), but
// numbers with every digit they need to read back exactly (the exporter rounds to 3 decimals).
#include <nlohmann/json.hpp>
#include <sstream>
#include <variant>

#include "dsl/detail/numbers.hpp"
#include "dsl/detail/rule_compile.hpp"
#include "dsl/detail/writers.hpp"
#include "fuzzy_engine/names.hpp"

namespace fuzzynav::dsl::detail {
namespace {

// The parameters FLL writes for a term, in fuzzylite's order, height last when it is not 1.
std::vector<double> term_parameters(const fuzzy::TermShape& shape) {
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
          return {};  // the formula is written as text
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
          p = {t.start, t.end};  // Ramp, Rectangle, SShape, ZShape
        if constexpr (requires { t.height; })
          if (t.height != 1.0) p.push_back(t.height);
        return p;
      },
      shape);
}

class FllWriter {
 public:
  explicit FllWriter(const fuzzy::EngineModel& model) : model_(model) {}

  WriteResult run() {
    if (model_.semantics == fuzzy::Semantics::Matlab) out_ << "#@semantics: matlab\n";
    if (!model_.properties_json.empty()) {
      const auto json = nlohmann::ordered_json::parse(model_.properties_json, nullptr, false);
      if (json.is_discarded() || !json.is_object())
        lossy("the model's properties are not a JSON object");
      else
        out_ << "#@properties: "
             << json.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
    }
    out_ << "Engine: " << line_text(model_.name, "the engine name") << "\n";
    if (!model_.description.empty())
      out_ << "description: " << line_text(model_.description, "the engine description") << "\n";
    for (const auto& v : model_.inputs) {
      out_ << "InputVariable: " << name(v.name, "variable") << "\n";
      common(v);
      terms(v.terms, v.name);
    }
    for (const auto& v : model_.outputs) {
      out_ << "OutputVariable: " << name(v.name, "variable") << "\n";
      common(v);
      out_ << "  aggregation: " << (v.aggregation ? fuzzy::name_of(*v.aggregation) : "none") << "\n";
      out_ << "  defuzzifier: " << defuzzifier(v.defuzzifier) << "\n";
      out_ << "  default: " << format_number(v.default_value) << "\n";
      if (std::isinf(v.default_value))
        lossy("output variable '" + v.name + "' has an infinite default value");
      out_ << "  lock-previous: " << boolean(v.lock_previous) << "\n";
      terms(v.terms, v.name);
    }
    for (const auto& b : model_.rule_blocks) {
      out_ << "RuleBlock: " << line_text(b.name, "a rule block name") << "\n";
      if (!b.description.empty())
        out_ << "  description: " << line_text(b.description, "a rule block description") << "\n";
      out_ << "  enabled: " << boolean(b.enabled) << "\n";
      out_ << "  conjunction: " << (b.conjunction ? fuzzy::name_of(*b.conjunction) : "none") << "\n";
      out_ << "  disjunction: " << (b.disjunction ? fuzzy::name_of(*b.disjunction) : "none") << "\n";
      out_ << "  implication: " << (b.implication ? fuzzy::name_of(*b.implication) : "none") << "\n";
      out_ << "  activation: " << activation(b.activation) << "\n";
      for (const auto& r : b.rules) {
        if (!r.enabled) lossy("rule '" + r.text + "' is disabled, which FLL cannot express");
        const std::string text = rule_text_for_writing(r, model_);
        if (text.empty())
          lossy("a rule of rule block '" + b.name + "' refers to variables or terms the model lacks");
        out_ << "  rule: " << text << "\n";
      }
    }
    WriteResult result;
    result.diagnostics = std::move(problems_);
    if (!has_errors(result.diagnostics)) result.text = out_.str();
    return result;
  }

 private:
  template <typename Variable>
  void common(const Variable& v) {
    if (!v.description.empty())
      out_ << "  description: " << line_text(v.description, "a variable description") << "\n";
    out_ << "  enabled: " << boolean(v.enabled) << "\n";
    out_ << "  range: " << number(v.minimum) << " " << number(v.maximum) << "\n";
    out_ << "  lock-range: " << boolean(v.lock_range) << "\n";
  }

  void terms(const std::vector<fuzzy::Term>& terms, const std::string& variable) {
    for (const auto& t : terms) {
      out_ << "  term: " << name(t.name, "term") << " " << fuzzy::term_type_name(t.shape);
      if (const auto* function = std::get_if<fuzzy::Function>(&t.shape))
        out_ << " " << line_text(function->formula, "the formula of term '" + t.name + "'");
      for (double p : term_parameters(t.shape)) out_ << " " << number(p);
      out_ << "\n";
      (void)variable;
    }
  }

  std::string defuzzifier(const std::optional<fuzzy::Defuzzifier>& d) {
    if (!d) return "none";
    std::string text(fuzzy::name_of(d->kind));
    if (d->kind == fuzzy::DefuzzifierKind::WeightedAverage || d->kind == fuzzy::DefuzzifierKind::WeightedSum)
      return text + " " + std::string(fuzzy::name_of(d->weighted_type));
    return text + " " + std::to_string(d->resolution);
  }

  std::string activation(const std::optional<fuzzy::Activation>& a) {
    using fuzzy::ActivationKind;
    if (!a) return "none";
    std::string text(fuzzy::name_of(a->kind));
    switch (a->kind) {
      case ActivationKind::Highest:
      case ActivationKind::Lowest:
        return text + " " + std::to_string(a->number_of_rules);
      case ActivationKind::First:
      case ActivationKind::Last:
        return text + " " + std::to_string(a->number_of_rules) + " " + number(a->threshold);
      case ActivationKind::Threshold:
        return text + " " + std::string(fuzzy::name_of(a->comparison)) + " " + number(a->threshold);
      default:
        return text;
    }
  }

  std::string number(double value) {
    if (!std::isfinite(value)) lossy("a range or parameter is not finite (" + format_number(value) + ")");
    return format_number(value);
  }
  static const char* boolean(bool value) { return value ? "true" : "false"; }

  std::string name(const std::string& text, const char* what) {
    if (!is_valid_name(text)) lossy(std::string("invalid ") + what + " name '" + text + "'");
    return text;
  }
  // A value that fills the rest of an FLL line: no comment sign, no line break, no blanks at
  // its ends (the importer would strip them).
  std::string line_text(const std::string& text, const std::string& what) {
    const bool padded = !text.empty() && (std::isspace(static_cast<unsigned char>(text.front())) ||
                                          std::isspace(static_cast<unsigned char>(text.back())));
    if (text.find_first_of("#\n\r") != std::string::npos || padded)
      lossy(what + " '" + text + "' has a '#', a line break or surrounding blanks, which FLL cannot keep");
    return text;
  }

  void lossy(std::string message) {
    problems_.push_back(
        model_diagnostic(Severity::Error, "cannot write FLL without loss: " + std::move(message)));
  }

  const fuzzy::EngineModel& model_;
  std::ostringstream out_;
  std::vector<Diagnostic> problems_;
};
}  // namespace

WriteResult write_fll(const fuzzy::EngineModel& model) { return FllWriter(model).run(); }

}  // namespace fuzzynav::dsl::detail
