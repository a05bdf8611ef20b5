// SPDX-License-Identifier: GPL-3.0-or-later
// JSON writer (docs/rulebase-json.md): every field of the model, numbers in the shortest form
// that reads back exactly, arrays of numbers on one line.
#include <cmath>
#include <nlohmann/json.hpp>
#include <variant>

#include "dsl/detail/writers.hpp"
#include "fuzzy_engine/names.hpp"

namespace fuzzynav::dsl::detail {
namespace {
using Json = nlohmann::ordered_json;

// The parameters of a term in FLL order, without the height (JSON keeps it apart).
std::vector<double> parameters_of(const fuzzy::TermShape& shape) {
  return std::visit(
      [](const auto& t) -> std::vector<double> {
        using T = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<T, fuzzy::Bell>)
          return {t.center, t.width, t.slope};
        else if constexpr (std::is_same_v<T, fuzzy::Binary>)
          return {t.start, t.direction};
        else if constexpr (std::is_same_v<T, fuzzy::Concave>)
          return {t.inflection, t.end};
        else if constexpr (std::is_same_v<T, fuzzy::Constant>)
          return {t.value};
        else if constexpr (std::is_same_v<T, fuzzy::Cosine>)
          return {t.center, t.width};
        else if constexpr (std::is_same_v<T, fuzzy::Discrete>) {
          std::vector<double> p;
          for (const auto& [x, y] : t.points) p.insert(p.end(), {x, y});
          return p;
        } else if constexpr (std::is_same_v<T, fuzzy::Gaussian>)
          return {t.mean, t.standard_deviation};
        else if constexpr (std::is_same_v<T, fuzzy::GaussianProduct>)
          return {t.mean_a, t.standard_deviation_a, t.mean_b, t.standard_deviation_b};
        else if constexpr (std::is_same_v<T, fuzzy::Linear>)
          return t.coefficients;
        else if constexpr (std::is_same_v<T, fuzzy::Function>)
          return {};
        else if constexpr (std::is_same_v<T, fuzzy::PiShape>)
          return {t.bottom_left, t.top_left, t.top_right, t.bottom_right};
        else if constexpr (std::is_same_v<T, fuzzy::SigmoidDifference> ||
                           std::is_same_v<T, fuzzy::SigmoidProduct>)
          return {t.left, t.rising, t.falling, t.right};
        else if constexpr (std::is_same_v<T, fuzzy::Sigmoid>)
          return {t.inflection, t.slope};
        else if constexpr (std::is_same_v<T, fuzzy::Spike>)
          return {t.center, t.width};
        else if constexpr (std::is_same_v<T, fuzzy::Trapezoid>)
          return {t.vertex_a, t.vertex_b, t.vertex_c, t.vertex_d};
        else if constexpr (std::is_same_v<T, fuzzy::Triangle>)
          return {t.vertex_a, t.vertex_b, t.vertex_c};
        else
          return {t.start, t.end};
      },
      shape);
}

// Pretty printing with two-space indentation, but arrays of numbers on one line.
void print(const Json& value, std::string& out, int indent) {
  const auto scalar_array = [](const Json& array) {
    for (const Json& element : array)
      if (!element.is_number() && !element.is_boolean() && !element.is_null()) return false;
    return true;
  };
  const std::string pad(static_cast<std::size_t>(indent) * 2, ' ');
  const std::string inner(static_cast<std::size_t>(indent + 1) * 2, ' ');
  const auto dump = [](const Json& scalar) {
    return scalar.dump(-1, ' ', false, Json::error_handler_t::replace);
  };
  if (value.is_object()) {
    if (value.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    std::size_t i = 0;
    for (const auto& [key, member] : value.items()) {
      out += inner + Json(key).dump() + ": ";
      print(member, out, indent + 1);
      out += ++i < value.size() ? ",\n" : "\n";
    }
    out += pad + "}";
  } else if (value.is_array()) {
    if (value.empty()) {
      out += "[]";
    } else if (scalar_array(value)) {
      out += "[";
      for (std::size_t i = 0; i < value.size(); ++i) out += (i ? ", " : "") + dump(value[i]);
      out += "]";
    } else {
      out += "[\n";
      for (std::size_t i = 0; i < value.size(); ++i) {
        out += inner;
        print(value[i], out, indent + 1);
        out += i + 1 < value.size() ? ",\n" : "\n";
      }
      out += pad + "]";
    }
  } else {
    out += dump(value);
  }
}

class JsonWriter {
 public:
  explicit JsonWriter(const fuzzy::EngineModel& model) : model_(model) {}

  WriteResult run() {
    Json root;
    root["version"] = 1;
    root["name"] = model_.name;
    root["description"] = model_.description;
    root["semantics"] = model_.semantics == fuzzy::Semantics::Matlab ? "matlab" : "fuzzylite";
    Json inputs = Json::array();
    for (const auto& v : model_.inputs) inputs.push_back(variable(v));
    root["inputs"] = std::move(inputs);
    Json outputs = Json::array();
    for (const auto& v : model_.outputs) {
      Json out = variable(v);
      out["aggregation"] = v.aggregation ? Json(std::string(fuzzy::name_of(*v.aggregation))) : Json(nullptr);
      out["defuzzifier"] = defuzzifier(v.defuzzifier);
      out["default"] =
          std::isnan(v.default_value) ? Json(nullptr) : number(v.default_value, "a default value");
      out["lock_previous"] = v.lock_previous;
      // Keep the terms last, as in FLL.
      Json terms = std::move(out["terms"]);
      out.erase("terms");
      out["terms"] = std::move(terms);
      outputs.push_back(std::move(out));
    }
    root["outputs"] = std::move(outputs);
    Json blocks = Json::array();
    for (const auto& b : model_.rule_blocks) blocks.push_back(block(b));
    root["rule_blocks"] = std::move(blocks);
    if (!model_.properties_json.empty()) {
      const Json properties = Json::parse(model_.properties_json, nullptr, false);
      if (properties.is_discarded() || !properties.is_object())
        lossy("the model's properties are not a JSON object");
      else
        root["properties"] = properties;
    }
    WriteResult result;
    result.diagnostics = std::move(problems_);
    if (!has_errors(result.diagnostics)) {
      std::string text;
      print(root, text, 0);
      result.text = text + "\n";
    }
    return result;
  }

 private:
  template <typename Variable>
  Json variable(const Variable& v) {
    Json out;
    out["name"] = v.name;
    out["description"] = v.description;
    out["enabled"] = v.enabled;
    out["range"] = Json::array({number(v.minimum, "a range"), number(v.maximum, "a range")});
    out["lock_range"] = v.lock_range;
    Json terms = Json::array();
    for (const auto& t : v.terms) {
      Json term;
      term["name"] = t.name;
      term["type"] = std::string(fuzzy::term_type_name(t.shape));
      if (const auto* function = std::get_if<fuzzy::Function>(&t.shape)) {
        term["formula"] = function->formula;
        terms.push_back(std::move(term));
        continue;
      }
      Json parameters = Json::array();
      for (double p : parameters_of(t.shape)) parameters.push_back(number(p, "a term parameter"));
      term["parameters"] = std::move(parameters);
      std::visit(
          [&](const auto& shape) {
            if constexpr (requires { shape.height; })
              if (shape.height != 1.0) term["height"] = number(shape.height, "a term height");
          },
          t.shape);
      terms.push_back(std::move(term));
    }
    out["terms"] = std::move(terms);
    return out;
  }

  Json defuzzifier(const std::optional<fuzzy::Defuzzifier>& d) {
    if (!d) return nullptr;
    Json out;
    out["type"] = std::string(fuzzy::name_of(d->kind));
    if (d->kind == fuzzy::DefuzzifierKind::WeightedAverage || d->kind == fuzzy::DefuzzifierKind::WeightedSum)
      out["weighted_type"] = std::string(fuzzy::name_of(d->weighted_type));
    else
      out["resolution"] = d->resolution;
    return out;
  }

  Json block(const fuzzy::RuleBlock& b) {
    using fuzzy::ActivationKind;
    Json out;
    out["name"] = b.name;
    out["description"] = b.description;
    out["enabled"] = b.enabled;
    out["conjunction"] = b.conjunction ? Json(std::string(fuzzy::name_of(*b.conjunction))) : Json(nullptr);
    out["disjunction"] = b.disjunction ? Json(std::string(fuzzy::name_of(*b.disjunction))) : Json(nullptr);
    out["implication"] = b.implication ? Json(std::string(fuzzy::name_of(*b.implication))) : Json(nullptr);
    if (!b.activation) {
      out["activation"] = nullptr;
    } else {
      Json a;
      a["type"] = std::string(fuzzy::name_of(b.activation->kind));
      switch (b.activation->kind) {
        case ActivationKind::Highest:
        case ActivationKind::Lowest:
          a["number_of_rules"] = b.activation->number_of_rules;
          break;
        case ActivationKind::First:
        case ActivationKind::Last:
          a["number_of_rules"] = b.activation->number_of_rules;
          a["threshold"] = number(b.activation->threshold, "an activation threshold");
          break;
        case ActivationKind::Threshold:
          a["comparison"] = std::string(fuzzy::name_of(b.activation->comparison));
          a["threshold"] = number(b.activation->threshold, "an activation threshold");
          break;
        default:
          break;
      }
      out["activation"] = std::move(a);
    }
    Json rules = Json::array();
    for (const auto& r : b.rules) {
      const std::string text = rule_text_for_writing(r, model_);
      if (text.empty())
        lossy("a rule of rule block '" + b.name + "' refers to variables or terms the model lacks");
      if (r.enabled)
        rules.push_back(text);
      else
        rules.push_back(Json{{"rule", text}, {"enabled", false}});
    }
    out["rules"] = std::move(rules);
    return out;
  }

  Json number(double value, const char* what) {
    if (!std::isfinite(value)) lossy(std::string(what) + " is not finite, which JSON cannot write");
    return value;
  }
  void lossy(std::string message) {
    problems_.push_back(
        model_diagnostic(Severity::Error, "cannot write JSON without loss: " + std::move(message)));
  }

  const fuzzy::EngineModel& model_;
  std::vector<Diagnostic> problems_;
};
}  // namespace

WriteResult write_json(const fuzzy::EngineModel& model) { return JsonWriter(model).run(); }

}  // namespace fuzzynav::dsl::detail
