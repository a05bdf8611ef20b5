// SPDX-License-Identifier: GPL-3.0-or-later
#include "dsl/detail/compile.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <span>
#include <string_view>

#include "dsl/detail/formula_compile.hpp"
#include "dsl/detail/membership.hpp"
#include "dsl/detail/numbers.hpp"
#include "dsl/detail/rule_compile.hpp"
#include "dsl/rulebase.hpp"
#include "fuzzy_engine/names.hpp"

namespace fuzzynav::dsl::detail {
namespace {
using namespace std::string_literals;
using fuzzy::TermShape;

// ---- term types -------------------------------------------------------------------------------
// Parameter names and order as fuzzylite 6 documents them; `height` is the optional trailing
// parameter of every shape but Constant, Linear (and Discrete, where it is the odd last value).
struct TermType {
  std::string_view name;
  std::array<std::string_view, 4> parameters;
  std::size_t count;
};
constexpr std::array<TermType, 21> kTermTypes{{
    {"Bell", {"center", "width", "slope"}, 3},
    {"Binary", {"start", "direction"}, 2},
    {"Concave", {"inflection", "end"}, 2},
    {"Constant", {"value"}, 1},
    {"Cosine", {"center", "width"}, 2},
    {"Discrete", {}, 0},
    {"Gaussian", {"mean", "standard_deviation"}, 2},
    {"GaussianProduct", {"mean_a", "standard_deviation_a", "mean_b", "standard_deviation_b"}, 4},
    {"Linear", {}, 0},
    {"PiShape", {"bottom_left", "top_left", "top_right", "bottom_right"}, 4},
    {"Ramp", {"start", "end"}, 2},
    {"Rectangle", {"start", "end"}, 2},
    {"Sigmoid", {"inflection", "slope"}, 2},
    {"SigmoidDifference", {"left", "rising", "falling", "right"}, 4},
    {"SigmoidProduct", {"left", "rising", "falling", "right"}, 4},
    {"Spike", {"center", "width"}, 2},
    {"SShape", {"start", "end"}, 2},
    {"Trapezoid", {"vertex_a", "vertex_b", "vertex_c", "vertex_d"}, 4},
    {"Triangle", {"vertex_a", "vertex_b", "vertex_c"}, 3},
    {"ZShape", {"start", "end"}, 2},
    {"Function", {}, 0},
}};
static_assert(kTermTypes.size() == std::variant_size_v<TermShape>);

TermShape make_shape(std::size_t type, const std::vector<double>& p, double h) {
  switch (type) {
    case 0:
      return fuzzy::Bell{p[0], p[1], p[2], h};
    case 1:
      return fuzzy::Binary{p[0], p[1], h};
    case 2:
      return fuzzy::Concave{p[0], p[1], h};
    case 3:
      return fuzzy::Constant{p[0]};
    case 4:
      return fuzzy::Cosine{p[0], p[1], h};
    case 6:
      return fuzzy::Gaussian{p[0], p[1], h};
    case 7:
      return fuzzy::GaussianProduct{p[0], p[1], p[2], p[3], h};
    case 9:
      return fuzzy::PiShape{p[0], p[1], p[2], p[3], h};
    case 10:
      return fuzzy::Ramp{p[0], p[1], h};
    case 11:
      return fuzzy::Rectangle{p[0], p[1], h};
    case 12:
      return fuzzy::Sigmoid{p[0], p[1], h};
    case 13:
      return fuzzy::SigmoidDifference{p[0], p[1], p[2], p[3], h};
    case 14:
      return fuzzy::SigmoidProduct{p[0], p[1], p[2], p[3], h};
    case 15:
      return fuzzy::Spike{p[0], p[1], h};
    case 16:
      return fuzzy::SShape{p[0], p[1], h};
    case 17:
      return fuzzy::Trapezoid{p[0], p[1], p[2], p[3], h};
    case 18:
      return fuzzy::Triangle{p[0], p[1], p[2], h};
    case 19:
      return fuzzy::ZShape{p[0], p[1], h};
    default:
      return fuzzy::Constant{0.0};  // Discrete and Linear are built by their callers
  }
}

std::string join(std::span<const std::string_view> words, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i)
    out += (i ? std::string(separator) : "") + std::string(words[i]);
  return out;
}

template <typename Enum>
std::vector<std::string> names_of(fuzzy::NameTable<Enum> table) {
  std::vector<std::string> names;
  for (const auto& [text, value] : table) names.emplace_back(text);
  return names;
}

std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  const std::string near = closest_name(name, candidates);
  return near.empty() ? std::string() : "; did you mean '" + near + "'?";
}

std::string plural(std::size_t n, std::string_view word) {
  return std::to_string(n) + " " + std::string(word) + (n == 1 ? "" : "s");
}

bool is_integral(fuzzy::DefuzzifierKind kind) {
  return kind != fuzzy::DefuzzifierKind::WeightedAverage && kind != fuzzy::DefuzzifierKind::WeightedSum;
}

// Where a model element was declared, for the checks that run after the whole file is read.
struct TermPlace {
  Where where;
  bool valid = false;  // parameters were all good (checks on its shape make sense)
};
struct VariablePlace {
  Where where;
  Where range_where;
  bool range_valid = false;
  std::vector<TermPlace> terms;
  std::vector<Where> linear_terms;    // positions of its Linear terms, by term index (else empty)
  bool defuzzifier_reported = false;  // a defuzzifier was written but is invalid (reported)
  bool aggregation_reported = false;
};

class Compiler {
 public:
  Compiler(const EngineSpec& spec, DiagnosticList& diagnostics) : spec_(spec), d_(diagnostics) {}

  std::optional<fuzzy::EngineModel> run() {
    model_.name = spec_.name.value;
    if (spec_.description) model_.description = spec_.description->value;
    semantics();
    properties();
    // Every variable's declaration, for hints about names used before they are declared.
    for (const auto& section : spec_.sections)
      if (const auto* v = std::get_if<VariableSpec>(&section))
        declarations_.emplace(v->name.value, v->name.where);
    for (const auto& section : spec_.sections) {
      if (const auto* v = std::get_if<VariableSpec>(&section))
        variable(*v);
      else
        rule_block(std::get<RuleBlockSpec>(section));
    }
    linear_terms();
    required_operators();
    if (spec_.variables_reported)
      ;  // the reader said what is missing
    else if (model_.inputs.empty() && model_.outputs.empty())
      d_.error({},
               "no variables: a rulebase needs input and output variables (InputVariable:, OutputVariable:)");
    else if (model_.outputs.empty())
      d_.error({}, "no output variable: nothing for the rules to conclude");
    else if (model_.inputs.empty())
      d_.error({}, "no input variable: nothing for the rules to test");
    warnings();
    if (d_.has_errors()) return std::nullopt;
    return std::move(model_);
  }

 private:
  // ---- engine-level settings ------------------------------------------------------------------
  void semantics() {
    if (!spec_.semantics) return;
    const std::string& value = spec_.semantics->value;
    if (value == "fuzzylite")
      model_.semantics = fuzzy::Semantics::Fuzzylite;
    else if (value == "matlab")
      model_.semantics = fuzzy::Semantics::Matlab;
    else
      d_.error(spec_.semantics->where, "unknown semantics " + quote_token(value) +
                                           " (expected 'fuzzylite' or 'matlab')" +
                                           did_you_mean(value, {"fuzzylite", "matlab"}));
  }

  void properties() {
    if (!spec_.properties) return;
    const auto json = nlohmann::ordered_json::parse(spec_.properties->value, nullptr, false);
    if (json.is_discarded())
      d_.error(spec_.properties->where, "properties are not valid JSON");
    else if (!json.is_object())
      d_.error(spec_.properties->where, "properties must be a JSON object ({...})");
    else
      model_.properties_json = json.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  }

  // ---- names ------------------------------------------------------------------------------------
  bool check_name(const LocatedText& name, std::string_view what) {
    if (name.value.empty()) {
      d_.error(name.where, "missing " + std::string(what) + " name");
      return false;
    }
    if (is_valid_name(name.value)) return true;
    if (is_reserved_word(name.value)) {
      const bool hedge = fuzzy::find_name(fuzzy::hedge_names(), name.value).has_value();
      d_.error(name.where, "'" + name.value + "' is " +
                               (hedge ? "a hedge" : "a keyword of the rule language") +
                               " and cannot name a " + std::string(what));
    } else {
      d_.error(name.where, "invalid " + std::string(what) + " name " + quote_token(name.value) +
                               ": a name has only letters, digits, '_' and '.'");
    }
    return false;
  }

  // ---- numbers ----------------------------------------------------------------------------------
  // A finite number, or an error naming `what` (e.g. "parameter 'mean' of term 'A'").
  std::optional<double> finite_number(const LocatedText& text, const std::string& what) {
    const ParsedNumber n = parse_number(text.value);
    if (n.error == NumberError::NotANumber) {
      d_.error(text.where, what + " is not a number: " + quote_token(text.value));
      return std::nullopt;
    }
    if (n.error == NumberError::OutOfRange) {
      d_.error(text.where, what + " is out of the range of a double: " + quote_token(text.value));
      return std::nullopt;
    }
    if (std::isnan(n.value) || std::isinf(n.value)) {
      d_.error(text.where, what + " must be a finite number, found " + quote_token(text.value));
      return std::nullopt;
    }
    return n.value;
  }

  // ---- variables --------------------------------------------------------------------------------
  void variable(const VariableSpec& v) {
    const char* kind = v.output ? "output variable" : "input variable";
    // A variable with an invalid name is kept (rules cannot name it anyway); a duplicate is not.
    bool name_ok = true;
    if (check_name(v.name, "variable")) {
      if (const auto first = seen_variables_.find(v.name.value); first != seen_variables_.end()) {
        d_.error(v.name.where, "duplicate variable name '" + v.name.value + "' (first declared at " +
                                   place_of(first->second, d_.source()) + ")");
        name_ok = false;
      } else {
        seen_variables_.emplace(v.name.value, v.name.where);
      }
    }
    VariablePlace place;
    place.where = v.where;
    place.range_where = v.range_where;
    place.defuzzifier_reported = v.defuzzifier_reported;
    place.aggregation_reported = v.aggregation_reported;
    double minimum = -INFINITY, maximum = INFINITY;
    if (!v.range) {
      if (!v.range_given)
        d_.error(v.name.where,
                 std::string(kind) + " '" + v.name.value +
                     "' has no range (fuzzylite would silently use -inf to inf): add 'range: MIN MAX'");
    } else {
      const auto low = finite_number(v.range->first, "range minimum");
      const auto high = finite_number(v.range->second, "range maximum");
      if (low && high) {
        if (*low > *high)
          d_.error(v.range->first.where, "range minimum " + v.range->first.value +
                                             " must be less than the maximum " + v.range->second.value);
        else if (!std::isfinite(*high - *low))
          // -1e308 1e308: every sample, normalisation and plot divides by the width: all NaN.
          d_.error(v.range->first.where, "range " + v.range->first.value + " " + v.range->second.value +
                                             " is wider than a double can hold (its width overflows to "
                                             "infinity): give a range whose width is a finite number");
        else if (*low == *high)
          d_.warning(v.range->first.where,
                     "range " + v.range->first.value + " " + v.range->second.value +
                         " is a single point (fuzzylite accepts it, e.g. the Takagi-Sugeno outputs of "
                         "converted MATLAB files): an integral defuzzifier's samples all fall on it and "
                         "lock-range pins the value there");
        else
          place.range_valid = true;
        minimum = *low;
        maximum = *high;
      }
    }
    std::vector<fuzzy::Term> terms;
    std::set<std::string> term_names;
    for (const TermSpec& t : v.terms) {
      if (check_name(t.name, "term") && !term_names.insert(t.name.value).second) {
        Where first;
        for (const TermSpec& other : v.terms)
          if (other.name.value == t.name.value) {
            first = other.name.where;
            break;
          }
        // fuzzylite accepts it, and every rule naming it refers to the first (its lookup by
        // name); converted MATLAB files have such duplicates (juggler.fis). Read as fuzzylite does.
        d_.warning(t.name.where, "duplicate term name '" + t.name.value + "' in " + kind + " '" +
                                     v.name.value + "' (first declared at " + place_of(first, d_.source()) +
                                     "): rules naming it refer to the first, as in fuzzylite");
      }
      TermPlace term_place{t.where, false};
      fuzzy::Term term{t.name.value, fuzzy::Constant{0.0}};
      if (auto shape = term_shape(t, v.name.value)) {
        term.shape = std::move(*shape);
        term_place.valid = true;
      }
      place.linear_terms.push_back(std::holds_alternative<fuzzy::Linear>(term.shape) ? t.type.where
                                                                                     : Where{});
      place.terms.push_back(std::move(term_place));
      terms.push_back(std::move(term));
    }
    const bool enabled = v.enabled ? v.enabled->value : true;
    const std::string description = v.description ? v.description->value : std::string();
    if (v.output) {
      fuzzy::OutputVariable out;
      out.name = v.name.value;
      out.description = description;
      out.enabled = enabled;
      out.minimum = minimum;
      out.maximum = maximum;
      out.lock_range = v.lock_range ? v.lock_range->value : false;
      out.terms = std::move(terms);
      if (v.aggregation) {
        out.aggregation = snorm(*v.aggregation, "aggregation");
        place.aggregation_reported = !out.aggregation && v.aggregation->value != "none";
      }
      if (v.defuzzifier) {
        out.defuzzifier = defuzzifier(*v.defuzzifier);
        place.defuzzifier_reported = !out.defuzzifier;
      }
      if (v.default_value) {
        const ParsedNumber n = parse_number(v.default_value->value);
        if (n.error != NumberError::None)
          d_.error(v.default_value->where,
                   "default value is not a number: " + quote_token(v.default_value->value) +
                       " (a number, or nan for none)");
        else if (std::isinf(n.value))
          d_.error(v.default_value->where, "default value must be a finite number or nan, found " +
                                               quote_token(v.default_value->value));
        else
          out.default_value = n.value;
      }
      out.lock_previous = v.lock_previous ? v.lock_previous->value : false;
      if (name_ok) {
        outputs_.push_back(std::move(place));
        model_.outputs.push_back(std::move(out));
      }
    } else {
      fuzzy::InputVariable in;
      in.name = v.name.value;
      in.description = description;
      in.enabled = enabled;
      in.minimum = minimum;
      in.maximum = maximum;
      in.lock_range = v.lock_range ? v.lock_range->value : false;
      in.terms = std::move(terms);
      if (name_ok) {
        inputs_.push_back(std::move(place));
        model_.inputs.push_back(std::move(in));
      }
    }
  }

  std::optional<TermShape> term_shape(const TermSpec& t, const std::string& variable) {
    const auto type_names = fuzzy::term_type_names();
    std::size_t type = kTermTypes.size();
    for (std::size_t i = 0; i < kTermTypes.size(); ++i)
      if (kTermTypes[i].name == t.type.value) type = i;
    const std::string term = "term '" + t.name.value + "'";
    if (t.reported) return std::nullopt;
    if (type == kTermTypes.size()) {
      if (t.type.value.empty()) return std::nullopt;  // reported by the reader
      d_.error(t.type.where, "unknown term type " + quote_token(t.type.value) +
                                 did_you_mean(t.type.value, {type_names.begin(), type_names.end()}));
      return std::nullopt;
    }
    const TermType& info = kTermTypes[type];
    const std::string type_name(info.name);
    if (type_name == "Function") return function_term(t, term);

    // Numbers first: every parameter must be a finite number.
    std::vector<double> values;
    bool numbers_ok = true;
    for (std::size_t i = 0; i < t.parameters.size(); ++i) {
      std::string what = "parameter " + std::to_string(i + 1);
      if (i < info.count)
        what = "parameter '" + std::string(info.parameters[i]) + "'";
      else if (i == info.count && info.count > 0 && t.height_in_parameters)
        what = "height";
      const auto value = finite_number(t.parameters[i], what + " of " + term + " (" + type_name + ")");
      numbers_ok = numbers_ok && value.has_value();
      values.push_back(value.value_or(0.0));
    }
    double height = 1.0;
    if (t.height && (type_name == "Constant" || type_name == "Linear")) {
      d_.error(t.height->where, term + ": " + type_name + " takes no height");
      return std::nullopt;
    }
    if (t.height) {
      const auto value = finite_number(*t.height, "height of " + term);
      if (!value) return std::nullopt;
      height = *value;
    }
    const bool fll_height = t.height_in_parameters;

    if (type_name == "Discrete") {
      std::size_t count = values.size();
      if (fll_height && count % 2 == 1 && count > 1) height = values[--count];
      if (count == 0 || count % 2 == 1) {
        d_.error(t.type.where, term + ": Discrete takes pairs of numbers 'x y' (at least one)" +
                                   std::string(fll_height ? " and an optional height" : "") + ", found " +
                                   plural(values.size(), "number"));
        return std::nullopt;
      }
      if (!numbers_ok) return std::nullopt;
      fuzzy::Discrete discrete;
      for (std::size_t i = 0; i < count; i += 2) {
        if (!discrete.points.empty() && values[i] < discrete.points.back().first) {
          d_.error(t.parameters[i].where, term + ": the x values of a Discrete term must not decrease (" +
                                              t.parameters[i].value + " after " + t.parameters[i - 2].value +
                                              ")");
          return std::nullopt;
        }
        discrete.points.emplace_back(values[i], values[i + 1]);
      }
      discrete.height = height;
      return discrete;
    }
    if (type_name == "Linear") {
      if (!numbers_ok) return std::nullopt;
      return fuzzy::Linear{values};  // the count is checked once all inputs are known
    }
    const bool takes_height = type_name != "Constant";
    const std::size_t most = info.count + (takes_height && fll_height ? 1 : 0);
    if (values.size() < info.count || values.size() > most) {
      const std::string expected = type_name + " takes " + plural(info.count, "parameter") + " (" +
                                   join({info.parameters.data(), info.count}, " ") + ")" +
                                   (most > info.count ? " and an optional height" : "");
      if (values.size() > most)
        d_.error(t.parameters[most].where,
                 term + ": " + expected + ", found " + plural(values.size(), "number"));
      else
        d_.error(t.type.where, term + ": " + expected + ", found " + plural(values.size(), "number"));
      return std::nullopt;
    }
    if (!numbers_ok) return std::nullopt;
    if (values.size() == info.count + 1) height = values.back();
    (void)variable;
    return make_shape(type, values, height);
  }

  // A Function term: its formula, over `x` and the variables declared before this one (as
  // fuzzylite loads it where it reads it).
  std::optional<TermShape> function_term(const TermSpec& t, const std::string& term) {
    if (t.height) {
      d_.error(t.height->where, term + ": Function takes no height");
      return std::nullopt;
    }
    if (!t.formula) {
      if (!t.parameters.empty())
        d_.error(t.parameters.front().where, term + ": a Function term's formula could not be read");
      else
        d_.error(t.type.where,
                 term + ": Function takes a formula, e.g. 'term: " + t.name.value + " Function x^2 + 1'");
      return std::nullopt;
    }
    const EmbeddedText& formula = *t.formula;
    CompiledFormula compiled = compile_formula(formula.text, model_, late_hint());
    for (const RuleMessage& m : compiled.messages) {
      const Where at{formula.source_offset(m.offset), formula.where.json_path};
      if (m.severity == Severity::Error)
        d_.error(at, term + ": " + m.message);
      else
        d_.warning(at, term + ": " + m.message);
    }
    if (!compiled.function) return std::nullopt;
    return std::move(*compiled.function);
  }

  // `rules`: for a rule (else for a formula).
  LateNameHint late_hint(bool rules = false) {
    return [this, rules](std::string_view name) -> std::string {
      const auto it = declarations_.find(std::string(name));
      if (it == declarations_.end()) return {};
      if (seen_variables_.count(std::string(name))) return {};
      return " (it is declared later, at " + place_of(it->second, d_.source()) +
             (rules ? ": fuzzylite reads a rule where it stands, so declare variables before the rule blocks "
                      "that use them)"
                    : ": fuzzylite loads a formula where it stands, so declare the variables it reads before "
                      "it)");
    };
  }

  // ---- operators --------------------------------------------------------------------------------
  std::optional<fuzzy::TNorm> tnorm(const LocatedText& name, const char* setting) {
    if (name.value == "none") return std::nullopt;
    if (auto value = fuzzy::find_name(fuzzy::tnorm_names(), name.value)) return value;
    if (fuzzy::find_name(fuzzy::snorm_names(), name.value))
      d_.error(name.where, "'" + name.value + "' is an S-norm, but " + setting + " takes a T-norm (" +
                               list(fuzzy::tnorm_names()) + ", or none)");
    else
      d_.error(name.where, "unknown T-norm " + quote_token(name.value) + " for " + setting +
                               did_you_mean(name.value, names_of(fuzzy::tnorm_names())));
    return std::nullopt;
  }
  std::optional<fuzzy::SNorm> snorm(const LocatedText& name, const char* setting) {
    if (name.value == "none") return std::nullopt;
    if (auto value = fuzzy::find_name(fuzzy::snorm_names(), name.value)) return value;
    if (fuzzy::find_name(fuzzy::tnorm_names(), name.value))
      d_.error(name.where, "'" + name.value + "' is a T-norm, but " + setting + " takes an S-norm (" +
                               list(fuzzy::snorm_names()) + ", or none)");
    else
      d_.error(name.where, "unknown S-norm " + quote_token(name.value) + " for " + setting +
                               did_you_mean(name.value, names_of(fuzzy::snorm_names())));
    return std::nullopt;
  }
  template <typename Enum>
  static std::string list(fuzzy::NameTable<Enum> table) {
    std::string out;
    for (const auto& [text, value] : table) out += (out.empty() ? "" : ", ") + std::string(text);
    return out;
  }

  std::optional<fuzzy::Defuzzifier> defuzzifier(const DefuzzifierSpec& spec) {
    const auto kind = fuzzy::find_name(fuzzy::defuzzifier_names(), spec.name.value);
    if (!kind) {
      d_.error(spec.name.where, "unknown defuzzifier " + quote_token(spec.name.value) +
                                    did_you_mean(spec.name.value, names_of(fuzzy::defuzzifier_names())) +
                                    " (" + list(fuzzy::defuzzifier_names()) + ", or none)");
      return std::nullopt;
    }
    fuzzy::Defuzzifier result;
    result.kind = *kind;
    if (is_integral(*kind)) {
      if (spec.weighted_type) {
        d_.error(spec.weighted_type->where, spec.name.value +
                                                " takes a resolution (a whole number of samples), "
                                                "found " +
                                                quote_token(spec.weighted_type->value));
        return std::nullopt;
      }
      if (spec.resolution) {
        const auto n = parse_integer(spec.resolution->value);
        if (!n || *n < 1 || *n > kMaxResolution) {
          // The limit of dsl/rulebase.hpp, here where the number is written (the check after
          // compilation has no position).
          d_.error(spec.resolution->where,
                   "resolution of " + spec.name.value + " must be a whole number from 1 to " +
                       std::to_string(kMaxResolution) + " (docs/reliability.md), found " +
                       quote_token(spec.resolution->value));
          return std::nullopt;
        }
        result.resolution = static_cast<int>(*n);
      }
    } else {
      if (spec.resolution) {
        d_.error(spec.resolution->where, spec.name.value + " takes a type (" +
                                             list(fuzzy::weighted_type_names()) + "), found " +
                                             quote_token(spec.resolution->value));
        return std::nullopt;
      }
      if (spec.weighted_type) {
        const auto type = fuzzy::find_name(fuzzy::weighted_type_names(), spec.weighted_type->value);
        if (!type) {
          d_.error(spec.weighted_type->where,
                   "unknown type " + quote_token(spec.weighted_type->value) + " of " + spec.name.value +
                       " (" + list(fuzzy::weighted_type_names()) + ")" +
                       did_you_mean(spec.weighted_type->value, names_of(fuzzy::weighted_type_names())));
          return std::nullopt;
        }
        result.weighted_type = *type;
      }
    }
    return result;
  }

  std::optional<fuzzy::Activation> activation(const ActivationSpec& spec) {
    if (spec.name.value == "none") return std::nullopt;
    const auto kind = fuzzy::find_name(fuzzy::activation_names(), spec.name.value);
    if (!kind) {
      d_.error(spec.name.where, "unknown activation method " + quote_token(spec.name.value) +
                                    did_you_mean(spec.name.value, names_of(fuzzy::activation_names())) +
                                    " (" + list(fuzzy::activation_names()) + ")");
      return std::nullopt;
    }
    using fuzzy::ActivationKind;
    fuzzy::Activation result;
    result.kind = *kind;
    const auto& p = spec.parameters;
    const std::string& name = spec.name.value;
    const auto wrong_count = [&](const std::string& expected) {
      const Where& at = p.empty() ? spec.name.where : p.front().where;
      d_.error(at, "activation " + name + " takes " + expected + ", found " + plural(p.size(), "parameter"));
    };
    const auto rule_count = [&](const LocatedText& text) -> bool {
      const auto n = parse_integer(text.value);
      if (!n || *n < 1 || *n > 1'000'000) {
        d_.error(text.where, "number of rules of activation " + name +
                                 " must be a whole number of at least 1, found " + quote_token(text.value));
        return false;
      }
      result.number_of_rules = static_cast<int>(*n);
      return true;
    };
    switch (*kind) {
      case ActivationKind::General:
      case ActivationKind::Proportional:
        if (!p.empty()) {
          wrong_count("no parameters");
          return std::nullopt;
        }
        return result;
      case ActivationKind::Highest:
      case ActivationKind::Lowest:
        if (p.size() != 1) {
          wrong_count("one parameter (the number of rules)");
          return std::nullopt;
        }
        if (!rule_count(p[0])) return std::nullopt;
        return result;
      case ActivationKind::First:
      case ActivationKind::Last:
        if (p.empty()) return result;
        if (p.size() != 2) {
          wrong_count("two parameters (the number of rules and the threshold) or none");
          return std::nullopt;
        }
        if (!rule_count(p[0])) return std::nullopt;
        if (const auto threshold = finite_number(p[1], "threshold of activation " + name))
          result.threshold = *threshold;
        else
          return std::nullopt;
        return result;
      case ActivationKind::Threshold: {
        if (p.empty()) return result;
        if (p.size() != 2) {
          wrong_count("two parameters (a comparison and the threshold, e.g. '>= 0.1') or none");
          return std::nullopt;
        }
        const auto comparison = fuzzy::find_name(fuzzy::comparison_names(), p[0].value);
        if (!comparison) {
          d_.error(p[0].where, "unknown comparison " + quote_token(p[0].value) +
                                   " of activation Threshold (" + list(fuzzy::comparison_names()) + ")");
          return std::nullopt;
        }
        result.comparison = *comparison;
        if (const auto threshold = finite_number(p[1], "threshold of activation Threshold"))
          result.threshold = *threshold;
        else
          return std::nullopt;
        return result;
      }
    }
    return result;
  }

  // ---- rule blocks ------------------------------------------------------------------------------
  void rule_block(const RuleBlockSpec& b) {
    fuzzy::RuleBlock block;
    block.name = b.name.value;
    if (b.description) block.description = b.description->value;
    block.enabled = b.enabled ? b.enabled->value : true;
    if (b.conjunction) block.conjunction = tnorm(*b.conjunction, "conjunction");
    if (b.disjunction) block.disjunction = snorm(*b.disjunction, "disjunction");
    if (b.implication) block.implication = tnorm(*b.implication, "implication");
    if (b.activation) block.activation = activation(*b.activation);
    BlockUse use;
    use.where = b.where;
    use.name = b.name.value;
    use.has_conjunction = b.conjunction.has_value() && block.conjunction.has_value();
    use.has_disjunction = b.disjunction.has_value() && block.disjunction.has_value();
    use.has_implication = b.implication.has_value() && block.implication.has_value();
    // A name written but not understood has been reported already: do not also say it is missing.
    use.operator_error = (b.conjunction && !block.conjunction && b.conjunction->value != "none") ||
                         (b.disjunction && !block.disjunction && b.disjunction->value != "none") ||
                         (b.implication && !block.implication && b.implication->value != "none");
    const LateNameHint hint = late_hint(/*rules=*/true);
    for (const RuleSpec& r : b.rules) {
      CompiledRule compiled = compile_rule(r.text, model_, hint);
      for (const RuleMessage& m : compiled.messages) {
        const Where at{r.source_offset(m.offset), r.where.json_path};
        if (m.severity == Severity::Error)
          d_.error(at, m.message);
        else
          d_.warning(at, m.message);
      }
      if (!compiled.rule) {
        continue;  // reported; the model is dropped
      }
      if (compiled.first_and != kNoOffset && !use.first_and)
        use.first_and = Where{r.source_offset(compiled.first_and), r.where.json_path};
      if (compiled.first_or != kNoOffset && !use.first_or)
        use.first_or = Where{r.source_offset(compiled.first_or), r.where.json_path};
      compiled.rule->enabled = r.enabled ? r.enabled->value : true;
      for (const fuzzy::Proposition& c : compiled.rule->consequents)
        if (!use.concluded.count(c.variable)) use.concluded.emplace(c.variable, r.where);
      block.rules.push_back(std::move(*compiled.rule));
    }
    blocks_.push_back(std::move(use));
    model_.rule_blocks.push_back(std::move(block));
  }

  // ---- checks on the whole model ------------------------------------------------------------
  void linear_terms() {
    const std::size_t inputs = model_.inputs.size();
    for (std::size_t v = 0; v < model_.outputs.size(); ++v)
      for (std::size_t t = 0; t < model_.outputs[v].terms.size(); ++t) {
        const auto* linear = std::get_if<fuzzy::Linear>(&model_.outputs[v].terms[t].shape);
        if (!linear || !outputs_[v].terms[t].valid) continue;
        const std::size_t n = linear->coefficients.size();
        if (n != inputs && n != inputs + 1)
          d_.error(outputs_[v].linear_terms[t],
                   "term '" + model_.outputs[v].terms[t].name +
                       "': Linear takes one "
                       "coefficient per input variable (" +
                       std::to_string(inputs) + ") and an optional constant, found " + plural(n, "number"));
      }
    for (std::size_t v = 0; v < model_.inputs.size(); ++v)
      for (std::size_t t = 0; t < model_.inputs[v].terms.size(); ++t)
        if (std::holds_alternative<fuzzy::Linear>(model_.inputs[v].terms[t].shape))
          d_.error(inputs_[v].linear_terms[t],
                   "term '" + model_.inputs[v].terms[t].name +
                       "': a Linear term belongs to an output variable (Takagi-Sugeno)");
  }

  // fuzzylite throws at evaluation time when a rule needs an operator its block lacks: report
  // it now, at the first place that needs it.
  void required_operators() {
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      const BlockUse& use = blocks_[b];
      if (use.operator_error) continue;
      const std::string block = use.name.empty() ? "the rule block" : "rule block '" + use.name + "'";
      if (use.first_and && !use.has_conjunction)
        d_.error(*use.first_and, "this rule uses 'and' but " + block +
                                     " has no conjunction operator (add e.g. 'conjunction: Minimum')");
      if (use.first_or && !use.has_disjunction)
        d_.error(*use.first_or, "this rule uses 'or' but " + block +
                                    " has no disjunction operator (add e.g. 'disjunction: Maximum')");
      if (!use.has_implication)
        for (const auto& [variable, where] : use.concluded) {
          const auto& defuzzifier = model_.outputs[static_cast<std::size_t>(variable)].defuzzifier;
          if (defuzzifier && is_integral(defuzzifier->kind)) {
            d_.error(where, "this rule concludes '" +
                                model_.outputs[static_cast<std::size_t>(variable)].name + "' (defuzzifier " +
                                std::string(fuzzy::name_of(defuzzifier->kind)) + "), but " + block +
                                " has no implication operator (add e.g. 'implication: Minimum')");
            break;
          }
        }
    }
    for (std::size_t v = 0; v < model_.outputs.size(); ++v) {
      const fuzzy::OutputVariable& out = model_.outputs[v];
      if (!out.enabled) continue;
      if (!out.defuzzifier) {
        if (!outputs_[v].defuzzifier_reported)
          d_.error(outputs_[v].where,
                   "output variable '" + out.name +
                       "' has no defuzzifier (add e.g. "
                       "'defuzzifier: Centroid 100'; fuzzylite would fail when evaluating it)");
      } else if (is_integral(out.defuzzifier->kind) && !out.aggregation &&
                 !outputs_[v].aggregation_reported) {
        d_.error(outputs_[v].where, "output variable '" + out.name + "' has no aggregation operator, which " +
                                        std::string(fuzzy::name_of(out.defuzzifier->kind)) +
                                        " needs (add e.g. 'aggregation: Maximum')");
      }
    }
  }

  // A Gaussian or bell whose width parameter is zero is 0 everywhere but at its centre, where it is
  // 0/0 = NaN (fuzzylite evaluates it so, and so do we: a rule using it there fires with NaN); a
  // negative one acts as its absolute value (the formulas square it), almost always a typo.
  static std::string degenerate_scale(const fuzzy::TermShape& shape) {
    const auto check = [](double value, const char* what) -> std::string {
      if (value == 0)
        return std::string(what) + " 0: the membership is 0 everywhere except NaN at its centre";
      if (value < 0)
        return std::string("negative ") + what + " " + format_short(value) + " acts as " +
               format_short(-value);
      return {};
    };
    if (const auto* g = std::get_if<fuzzy::Gaussian>(&shape))
      return check(g->standard_deviation, "standard deviation");
    if (const auto* g = std::get_if<fuzzy::GaussianProduct>(&shape)) {
      if (std::string why = check(g->standard_deviation_a, "first standard deviation"); !why.empty())
        return why;
      return check(g->standard_deviation_b, "second standard deviation");
    }
    if (const auto* b = std::get_if<fuzzy::Bell>(&shape)) return check(b->width, "width");
    return {};
  }

  void warnings() {
    if (d_.has_errors()) return;  // the model is not usable: warnings would be noise
    std::size_t rules = 0;
    for (const auto& block : model_.rule_blocks) rules += block.rules.size();
    if (rules == 0) d_.warning({}, "no rules: every output will be its default value");
    // A term that never reaches 0.1 % of its height inside the range is practically outside it.
    constexpr double kOutsideFraction = 1e-3;
    const auto outside = [&](const auto& variable, const VariablePlace& place, const char* kind) {
      if (!place.range_valid) return;
      for (std::size_t t = 0; t < variable.terms.size(); ++t) {
        const fuzzy::Term& term = variable.terms[t];
        if (std::holds_alternative<fuzzy::Linear>(term.shape) ||
            std::holds_alternative<fuzzy::Constant>(term.shape) ||
            std::holds_alternative<fuzzy::Function>(term.shape))
          continue;
        if (const std::string why = degenerate_scale(term.shape); !why.empty()) {
          d_.warning(place.terms[t].where,
                     "term '" + term.name + "' of " + kind + " '" + variable.name + "': " + why);
          continue;  // its membership is not a curve: "outside the range" would mislead
        }
        const double height = height_of(term.shape);
        if (height <= 0) continue;
        const double peak = max_membership(term.shape, variable.minimum, variable.maximum);
        if (peak < kOutsideFraction * height)
          d_.warning(place.terms[t].where, "term '" + term.name + "' lies entirely outside the range [" +
                                               format_short(variable.minimum) + ", " +
                                               format_short(variable.maximum) + "] of " + kind + " '" +
                                               variable.name + "' (its membership there is at most " +
                                               format_short(peak) + ")");
      }
    };
    for (std::size_t v = 0; v < model_.inputs.size(); ++v)
      outside(model_.inputs[v], inputs_[v], "input variable");
    for (std::size_t v = 0; v < model_.outputs.size(); ++v)
      outside(model_.outputs[v], outputs_[v], "output variable");
    if (rules == 0) return;
    std::vector<std::vector<bool>> used_inputs(model_.inputs.size()), used_outputs(model_.outputs.size());
    for (std::size_t v = 0; v < model_.inputs.size(); ++v)
      used_inputs[v].assign(model_.inputs[v].terms.size(), false);
    for (std::size_t v = 0; v < model_.outputs.size(); ++v)
      used_outputs[v].assign(model_.outputs[v].terms.size(), false);
    for (const auto& block : model_.rule_blocks)
      for (const auto& rule : block.rules) {
        for (const auto& p : rule.propositions)
          if (p.term != fuzzy::kNoTerm)
            (p.kind == fuzzy::VariableKind::Output
                 ? used_outputs
                 : used_inputs)[static_cast<std::size_t>(p.variable)][static_cast<std::size_t>(p.term)] =
                true;
        for (const auto& c : rule.consequents)
          used_outputs[static_cast<std::size_t>(c.variable)][static_cast<std::size_t>(c.term)] = true;
      }
    const auto unused = [&](const auto& variables, const auto& used, const auto& places, const char* kind) {
      for (std::size_t v = 0; v < variables.size(); ++v)
        for (std::size_t t = 0; t < variables[v].terms.size(); ++t)
          if (!used[v][t])
            d_.warning(places[v].terms[t].where, "term '" + variables[v].terms[t].name + "' of " + kind +
                                                     " '" + variables[v].name + "' is not used by any rule");
    };
    unused(model_.inputs, used_inputs, inputs_, "input variable");
    unused(model_.outputs, used_outputs, outputs_, "output variable");
  }

  static std::string format_short(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
    return buffer;
  }

  struct BlockUse {
    Where where;
    std::string name;
    bool has_conjunction = false, has_disjunction = false, has_implication = false, operator_error = false;
    std::optional<Where> first_and, first_or;
    std::map<std::int32_t, Where> concluded;  // output variable -> first rule concluding it
  };

  const EngineSpec& spec_;
  DiagnosticList& d_;
  fuzzy::EngineModel model_;
  std::map<std::string, Where> declarations_;
  std::map<std::string, Where> seen_variables_;
  std::vector<VariablePlace> inputs_, outputs_;
  std::vector<BlockUse> blocks_;
};
}  // namespace

std::string place_of(const Where& where, const SourceText& source) {
  if (where.offset != kNoOffset) return "line " + std::to_string(source.position(where.offset).line);
  if (!where.json_path.empty()) return where.json_path;
  return "an earlier place";
}

std::optional<fuzzy::EngineModel> compile(const EngineSpec& spec, DiagnosticList& diagnostics) {
  return Compiler(spec, diagnostics).run();
}

}  // namespace fuzzynav::dsl::detail
