// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav test-mf RULEBASE EXPECTATIONS.json: data-driven tests of a rulebase, single
// membership functions and whole-engine cases, in the format docs/test-mf.md defines.
//
// The file is read and checked whole first (every malformed case is reported at its line and
// column, with its JSON path, and nothing runs); then every case runs on the compiled engine
// (a fresh state per evaluation), each broken condition is one line on stderr, and a summary
// goes to stdout. Exit status: 0 every case passed, 1 a case failed or the file is invalid,
// 2 usage error.
#include <CLI/App.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "apps/rulebase_loader.hpp"
#include "common/detail/json.hpp"
#include "common/json.hpp"
#include "common/limits.hpp"
#include "common/text_file.hpp"
#include "dsl/diagnostic.hpp"
#include "dsl/rulebase.hpp"
#include "fuzzy_engine/coverage.hpp"
#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/membership.hpp"

namespace fuzzynav::app {
namespace {

using nlohmann::json;

// ---- conditions --------------------------------------------------------------------------------

// Slack of `==`, `!=` without a tolerance, and of the monotone sequence conditions: rounding in
// the centroid sums (docs/test-mf.md), far below any behaviour a rule designer states.
constexpr double kSlack = 1e-9;

struct Condition {
  enum class Kind {
    Less,
    LessEqual,
    Greater,
    GreaterEqual,
    Equal,
    NotEqual,
    In,
    IsNan,
    NotNan,
    NonDecreasing,
    NonIncreasing,
    Increasing,
    Decreasing
  };
  Kind kind = Kind::Equal;
  double a = 0.0, b = 0.0;
  double tolerance = kSlack;
  bool low_open = false, high_open = false;
  std::string text;  // as written

  bool sequence() const {
    return kind == Kind::NonDecreasing || kind == Kind::NonIncreasing || kind == Kind::Increasing ||
           kind == Kind::Decreasing;
  }

  // A point condition on v (a NaN value fails every comparison).
  bool holds(double v) const {
    switch (kind) {
      case Kind::Less:
        return v < a;
      case Kind::LessEqual:
        return v <= a;
      case Kind::Greater:
        return v > a;
      case Kind::GreaterEqual:
        return v >= a;
      case Kind::Equal:
        return std::fabs(v - a) <= tolerance;
      case Kind::NotEqual:
        return std::fabs(v - a) > tolerance;
      case Kind::In:
        return (low_open ? v > a : v >= a) && (high_open ? v < b : v <= b);
      case Kind::IsNan:
        return std::isnan(v);
      case Kind::NotNan:
        return !std::isnan(v);
      default:
        return false;
    }
  }

  // A sequence condition on consecutive values (previous, next).
  bool holds(double previous, double next) const {
    switch (kind) {
      case Kind::NonDecreasing:
        return next >= previous - kSlack;
      case Kind::NonIncreasing:
        return next <= previous + kSlack;
      case Kind::Increasing:
        return next > previous;
      case Kind::Decreasing:
        return next < previous;
      default:
        return false;
    }
  }
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A number written in an expectation, blanks around it allowed (app::parse_number takes none).
// Only finite numbers: "<= nan" compares false with everything and "< inf" with nothing useful
// (the conditions 'nan' and 'not nan' test for NaN).
std::optional<double> parse_trimmed_number(std::string_view text) {
  const auto value = parse_number(trim(text));
  if (!value || !std::isfinite(*value)) return std::nullopt;
  return value;
}

std::optional<Condition> parse_condition(std::string_view written) {
  Condition c;
  c.text = std::string(trim(written));
  const std::string_view text = c.text;
  using Kind = Condition::Kind;
  static const std::pair<std::string_view, Kind> words[] = {{"nan", Kind::IsNan},
                                                            {"not nan", Kind::NotNan},
                                                            {"nondecreasing", Kind::NonDecreasing},
                                                            {"nonincreasing", Kind::NonIncreasing},
                                                            {"increasing", Kind::Increasing},
                                                            {"decreasing", Kind::Decreasing}};
  for (const auto& [word, kind] : words)
    if (text == word) {
      c.kind = kind;
      return c;
    }
  if (text.rfind("in", 0) == 0 && text.size() > 2) {
    const std::string_view range = trim(text.substr(2));
    const auto comma = range.find(',');
    if (range.size() < 2 || comma == std::string_view::npos) return std::nullopt;
    const char open = range.front(), close = range.back();
    if ((open != '[' && open != '(') || (close != ']' && close != ')')) return std::nullopt;
    const auto a = parse_trimmed_number(range.substr(1, comma - 1));
    const auto b = parse_trimmed_number(range.substr(comma + 1, range.size() - comma - 2));
    if (!a || !b || !(*a <= *b)) return std::nullopt;
    c.kind = Kind::In;
    c.a = *a;
    c.b = *b;
    c.low_open = open == '(';
    c.high_open = close == ')';
    return c;
  }
  static const std::pair<std::string_view, Kind> operators[] = {
      {"<=", Kind::LessEqual}, {">=", Kind::GreaterEqual}, {"==", Kind::Equal},
      {"!=", Kind::NotEqual},  {"<", Kind::Less},          {">", Kind::Greater}};
  for (const auto& [op, kind] : operators) {
    if (text.rfind(op, 0) != 0) continue;
    std::string_view rest = text.substr(op.size());
    const auto plus_minus = rest.find("+-");
    if (plus_minus != std::string_view::npos) {
      if (kind != Kind::Equal && kind != Kind::NotEqual) return std::nullopt;
      const auto tolerance = parse_trimmed_number(rest.substr(plus_minus + 2));
      if (!tolerance || !(*tolerance >= 0.0)) return std::nullopt;
      c.tolerance = *tolerance;
      rest = rest.substr(0, plus_minus);
    }
    const auto a = parse_trimmed_number(rest);
    if (!a) return std::nullopt;
    c.kind = kind;
    c.a = *a;
    return c;
  }
  return std::nullopt;
}

// ---- the expectations, checked ---------------------------------------------------------------

struct Check {
  enum class Target { Membership, Output, Rule };
  Target target = Target::Output;
  std::size_t output = 0;  // Output
  fuzzy::RuleRef rule;     // Rule
  std::string label;       // "speed", "rule 8", "proximityFwd NEAR(0.5)"
  Condition condition;
  std::string pointer;  // JSON pointer of the condition
};

struct Sweep {
  std::size_t input = 0;
  double from = 0.0, to = 0.0;
  std::size_t steps = 2;
};

struct Case {
  std::size_t number = 0;  // 1-based, file order
  std::string name;
  std::string pointer;  // "/cases/3"
  bool membership = false;
  const fuzzy::TermShape* shape = nullptr;  // membership cases
  double x = 0.0;
  std::vector<double> inputs;  // engine cases, model order
  std::optional<Sweep> sweep;
  std::vector<Check> checks;
};

struct Expectations {
  std::vector<Case> cases;
  std::vector<dsl::Diagnostic> errors;
};

constexpr std::size_t kMaxSweepSteps = 100'000;

class ExpectationReader {
 public:
  ExpectationReader(const fuzzy::EngineModel& model, std::string file, std::string text)
      : model_(model), file_(std::move(file)), text_(std::move(text)), positions_(text_) {}

  Expectations read(const json& root) {
    if (!root.is_object()) {
      error("", "", "expected an object {\"cases\": [...]}");
      return std::move(result_);
    }
    unknown_keys(root, "", "", {"description", "defaults", "cases", "$schema"});
    std::vector<std::optional<double>> defaults(model_.inputs.size());
    if (root.contains("defaults")) {
      const json& d = root["defaults"];
      if (!d.is_object()) {
        error("/defaults", "", "expected an object {\"inputs\": {...}}");
      } else {
        unknown_keys(d, "/defaults", "", {"inputs"});
        if (d.contains("inputs")) read_inputs(d["inputs"], "/defaults/inputs", "", defaults);
      }
    }
    if (!root.contains("cases") || !root["cases"].is_array()) {
      error(root.contains("cases") ? "/cases" : "", "", "expected \"cases\": an array of cases");
      return std::move(result_);
    }
    const json& cases = root["cases"];
    // No case checks nothing: a file whose cases were all lost would pass.
    if (cases.empty()) error("/cases", "", "\"cases\" is empty: give at least one case to check");
    for (std::size_t k = 0; k < cases.size(); ++k) read_case(cases[k], k, defaults);
    return std::move(result_);
  }

 private:
  static std::string token(const std::string& key) {
    std::string out;
    for (char c : key) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    return out;
  }

  void error(const std::string& pointer, const std::string& where, std::string message) {
    dsl::Diagnostic d;
    d.file = file_;
    d.json_path = pointer.empty() ? "/" : pointer;
    d.message = where + message;
    if (const auto offset = positions_.value_offset(pointer)) {
      const dsl::SourcePosition at = dsl::position_of(text_, *offset);
      d.line = at.line;
      d.column = at.column;
      d.source_line = std::string(at.line_text);
    }
    result_.errors.push_back(std::move(d));
  }

  void unknown_keys(const json& object, const std::string& pointer, const std::string& where,
                    std::vector<std::string> known) {
    for (const auto& [key, value] : object.items()) {
      if (std::find(known.begin(), known.end(), key) != known.end()) continue;
      std::string message = "unknown key '" + key + "'";
      const std::string suggestion = dsl::closest_name(key, known);
      if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
      error(pointer + "/" + token(key), where, message);
    }
  }

  template <typename Variables>
  static std::vector<std::string> names_of(const Variables& variables) {
    std::vector<std::string> names;
    for (const auto& v : variables) names.push_back(v.name);
    return names;
  }

  // "unknown term 'LWO' of variable 'x'; did you mean 'LOW'?"
  std::string unknown(const std::string& what, const std::string& name, const std::vector<std::string>& known,
                      const std::string& of = {}) {
    std::string message = "unknown " + what + " '" + name + "'" + of;
    const std::string suggestion = dsl::closest_name(name, known);
    if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
    return message;
  }

  std::optional<std::size_t> input_index(const std::string& name) const {
    for (std::size_t i = 0; i < model_.inputs.size(); ++i)
      if (model_.inputs[i].name == name) return i;
    return std::nullopt;
  }

  void read_inputs(const json& inputs, const std::string& pointer, const std::string& where,
                   std::vector<std::optional<double>>& values) {
    if (!inputs.is_object()) {
      error(pointer, where, "expected an object {INPUT: VALUE, ...}");
      return;
    }
    for (const auto& [name, value] : inputs.items()) {
      const std::string at = pointer + "/" + token(name);
      const auto index = input_index(name);
      if (!index) {
        error(at, where, unknown("input", name, names_of(model_.inputs)));
      } else if (!value.is_number()) {
        error(at, where, "the value of input '" + name + "' must be a number");
      } else {
        values[*index] = value.get<double>();
      }
    }
  }

  // One condition or an array of conditions at `pointer`.
  void read_conditions(const json& value, const std::string& pointer, const std::string& where, Check base,
                       bool sequences_allowed, Case& c) {
    const auto one = [&](const json& v, const std::string& at) {
      if (!v.is_string()) {
        error(at, where,
              "expected a condition string such as \"<= 0.3\", \"in [0, 1]\" or \"nondecreasing\"");
        return;
      }
      const auto condition = parse_condition(v.get<std::string>());
      if (!condition) {
        error(at, where,
              "condition '" + v.get<std::string>() +
                  "' does not parse (expected <, <=, >, >=, == or != and a number, '== A +- T', 'in [A, B]', "
                  "'nan', 'not nan', 'nondecreasing', 'nonincreasing', 'increasing' or 'decreasing')");
        return;
      }
      if (condition->sequence() && !sequences_allowed) {
        error(at, where,
              "'" + condition->text + "' compares the steps of a sweep; this case has no \"sweep\"");
        return;
      }
      Check check = base;
      check.condition = *condition;
      check.pointer = at;
      c.checks.push_back(std::move(check));
    };
    if (value.is_array()) {
      if (value.empty()) error(pointer, where, "expected at least one condition");
      for (std::size_t k = 0; k < value.size(); ++k) one(value[k], pointer + "/" + std::to_string(k));
    } else {
      one(value, pointer);
    }
  }

  void read_case(const json& item, std::size_t index, const std::vector<std::optional<double>>& defaults) {
    Case c;
    c.number = index + 1;
    c.pointer = "/cases/" + std::to_string(index);
    std::string where = "case " + std::to_string(c.number) + ": ";
    if (!item.is_object()) {
      error(c.pointer, where, "expected an object with \"name\" and either \"mf\" or \"inputs\"");
      return;
    }
    if (!item.contains("name") || !item["name"].is_string() || item["name"].get<std::string>().empty()) {
      error(item.contains("name") ? c.pointer + "/name" : c.pointer, where,
            "expected \"name\": a non-empty string");
    } else {
      c.name = item["name"].get<std::string>();
      where = "case " + std::to_string(c.number) + " \"" + c.name + "\": ";
    }
    const std::size_t errors_before = result_.errors.size();
    if (item.contains("mf") == item.contains("inputs")) {
      error(c.pointer, where, "a case has either \"mf\": [VARIABLE, TERM, X] or \"inputs\": {...}");
      return;
    }
    if (item.contains("mf")) {
      c.membership = true;
      unknown_keys(item, c.pointer, where, {"name", "description", "mf", "expect"});
      read_membership(item["mf"], c.pointer + "/mf", where, c);
      if (!item.contains("expect"))
        error(c.pointer, where, "expected \"expect\": a condition or an array of them");
      else
        read_conditions(item["expect"], c.pointer + "/expect", where, membership_check(item["mf"]), false, c);
    } else {
      unknown_keys(item, c.pointer, where, {"name", "description", "inputs", "expect", "rules", "sweep"});
      std::vector<std::optional<double>> values = defaults;
      read_inputs(item["inputs"], c.pointer + "/inputs", where, values);
      if (item.contains("sweep")) read_sweep(item["sweep"], c.pointer + "/sweep", where, c);
      std::string missing;
      for (std::size_t i = 0; i < values.size(); ++i)
        if (!values[i] && !(c.sweep && c.sweep->input == i))
          missing += (missing.empty() ? "" : ", ") + model_.inputs[i].name;
      if (!missing.empty())
        error(c.pointer + "/inputs", where,
              "no value for input(s) " + missing + " (give them here or in defaults.inputs)");
      for (const auto& v : values) c.inputs.push_back(v.value_or(0.0));
      if (!item.contains("expect") && !item.contains("rules"))
        error(c.pointer, where, "expected \"expect\": {OUTPUT: CONDITION, ...} (or \"rules\")");
      if (item.contains("expect")) read_output_conditions(item["expect"], c.pointer + "/expect", where, c);
      if (item.contains("rules")) read_rule_conditions(item["rules"], c.pointer + "/rules", where, c);
    }
    if (result_.errors.size() == errors_before) result_.cases.push_back(std::move(c));
  }

  Check membership_check(const json& mf) const {
    Check check;
    check.target = Check::Target::Membership;
    if (mf.is_array() && mf.size() == 3 && mf[0].is_string() && mf[1].is_string() && mf[2].is_number()) {
      char x[32];
      std::snprintf(x, sizeof x, "%.6g", mf[2].get<double>());
      check.label = mf[0].get<std::string>() + " " + mf[1].get<std::string>() + "(" + x + ")";
    }
    return check;
  }

  void read_membership(const json& mf, const std::string& pointer, const std::string& where, Case& c) {
    if (!mf.is_array() || mf.size() != 3 || !mf[0].is_string() || !mf[1].is_string() || !mf[2].is_number()) {
      error(pointer, where, "expected \"mf\": [VARIABLE, TERM, X] (two strings and a number)");
      return;
    }
    const std::string variable = mf[0].get<std::string>();
    const std::string term = mf[1].get<std::string>();
    const std::vector<fuzzy::Term>* terms = nullptr;
    for (const auto& in : model_.inputs)
      if (in.name == variable) terms = &in.terms;
    for (const auto& out : model_.outputs)
      if (!terms && out.name == variable) terms = &out.terms;
    if (!terms) {
      std::vector<std::string> names = names_of(model_.inputs);
      for (const auto& out : model_.outputs) names.push_back(out.name);
      error(pointer + "/0", where, unknown("variable", variable, names));
      return;
    }
    for (const fuzzy::Term& t : *terms)
      if (t.name == term) c.shape = &t.shape;
    if (!c.shape) {
      error(pointer + "/1", where,
            unknown("term", term, names_of(*terms), " of variable '" + variable + "'"));
      return;
    }
    if (std::holds_alternative<fuzzy::Linear>(*c.shape)) {
      error(pointer + "/1", where,
            "term '" + term + "' is Linear: it depends on every input; test it in an engine case");
      return;
    }
    c.x = mf[2].get<double>();
  }

  void read_sweep(const json& sweep, const std::string& pointer, const std::string& where, Case& c) {
    if (!sweep.is_object()) {
      error(pointer, where,
            "expected \"sweep\": {\"variable\": INPUT, \"from\": A, \"to\": B, \"steps\": N}");
      return;
    }
    unknown_keys(sweep, pointer, where, {"variable", "from", "to", "steps"});
    Sweep s;
    bool ok = true;
    if (!sweep.contains("variable") || !sweep["variable"].is_string()) {
      error(sweep.contains("variable") ? pointer + "/variable" : pointer, where,
            "expected \"variable\": an input name");
      ok = false;
    } else if (const auto index = input_index(sweep["variable"].get<std::string>())) {
      s.input = *index;
    } else {
      error(pointer + "/variable", where,
            unknown("input", sweep["variable"].get<std::string>(), names_of(model_.inputs)));
      ok = false;
    }
    for (const char* key : {"from", "to"}) {
      if (!sweep.contains(key) || !sweep[key].is_number() || !std::isfinite(sweep[key].get<double>())) {
        error(sweep.contains(key) ? pointer + "/" + key : pointer, where,
              std::string("expected \"") + key + "\": a number");
        ok = false;
      }
    }
    if (!sweep.contains("steps") || !sweep["steps"].is_number_integer() ||
        sweep["steps"].get<long long>() < 2 ||
        sweep["steps"].get<long long>() > static_cast<long long>(kMaxSweepSteps)) {
      error(sweep.contains("steps") ? pointer + "/steps" : pointer, where,
            "expected \"steps\": an integer from 2 to " + std::to_string(kMaxSweepSteps));
      ok = false;
    }
    if (!ok) return;
    s.from = sweep["from"].get<double>();
    s.to = sweep["to"].get<double>();
    s.steps = static_cast<std::size_t>(sweep["steps"].get<long long>());
    // From 1e308 to -1e308 the step (to - from) overflows: every point would be nan or -inf.
    if (!std::isfinite(s.to - s.from)) {
      error(pointer + "/to", where,
            "the sweep from " + number_text(s.from) + " to " + number_text(s.to) +
                " spans more than a double can hold");
      return;
    }
    c.sweep = s;
  }

  void read_output_conditions(const json& expect, const std::string& pointer, const std::string& where,
                              Case& c) {
    if (!expect.is_object()) {
      error(pointer, where, "expected an object {OUTPUT: CONDITION or [CONDITION, ...]}");
      return;
    }
    for (const auto& [name, value] : expect.items()) {
      const std::string at = pointer + "/" + token(name);
      std::optional<std::size_t> index;
      for (std::size_t o = 0; o < model_.outputs.size(); ++o)
        if (model_.outputs[o].name == name) index = o;
      if (!index) {
        error(at, where, unknown("output", name, names_of(model_.outputs)));
        continue;
      }
      Check base;
      base.target = Check::Target::Output;
      base.output = *index;
      base.label = name;
      read_conditions(value, at, where, base, c.sweep.has_value(), c);
    }
  }

  void read_rule_conditions(const json& rules, const std::string& pointer, const std::string& where,
                            Case& c) {
    if (!rules.is_object()) {
      error(pointer, where, "expected an object {RULE: CONDITION, ...} with RULE \"8\" or \"BLOCK/RULE\"");
      return;
    }
    for (const auto& [key, value] : rules.items()) {
      const std::string at = pointer + "/" + token(key);
      const auto slash = key.find('/');
      const auto block = slash == std::string::npos ? std::optional<double>(1.0)
                                                    : parse_trimmed_number(key.substr(0, slash));
      const auto rule = parse_trimmed_number(slash == std::string::npos ? key : key.substr(slash + 1));
      // 1-based whole numbers, small enough to convert (no rulebase has 10^9 rules).
      const bool whole = block && rule && *block == std::floor(*block) && *rule == std::floor(*rule) &&
                         *block >= 1 && *rule >= 1 && *block <= 1e9 && *rule <= 1e9;
      if (!whole) {
        error(at, where,
              "'" + key + "' is not a rule: write its 1-based number (\"8\") or \"BLOCK/RULE\" (\"2/3\")");
        continue;
      }
      const auto b = static_cast<std::size_t>(*block) - 1;
      const auto r = static_cast<std::size_t>(*rule) - 1;
      if (b >= model_.rule_blocks.size() || r >= model_.rule_blocks[b].rules.size()) {
        error(at, where,
              "no rule " + key + ": " +
                  (b < model_.rule_blocks.size()
                       ? "rule block " + std::to_string(b + 1) + " has " +
                             std::to_string(model_.rule_blocks[b].rules.size()) + " rules"
                       : "the rulebase has " + std::to_string(model_.rule_blocks.size()) + " rule blocks"));
        continue;
      }
      Check base;
      base.target = Check::Target::Rule;
      base.rule = {b, r};
      base.label = "rule " + key + " activation";
      read_conditions(value, at, where, base, c.sweep.has_value(), c);
    }
  }

  const fuzzy::EngineModel& model_;
  std::string file_;
  std::string text_;
  common::JsonIndex positions_;  // views text_
  Expectations result_;
};

// ---- running -----------------------------------------------------------------------------------

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

std::string inputs_text(const fuzzy::EngineModel& model, const std::vector<double>& inputs) {
  std::string text;
  for (std::size_t i = 0; i < inputs.size(); ++i)
    text += (i ? " " : "") + model.inputs[i].name + "=" + number(inputs[i]);
  return text;
}

class CaseRunner {
 public:
  CaseRunner(const fuzzy::EngineModel& model, std::string file, const std::string& text)
      : model_(model),
        engine_(fuzzy::compile(model)),
        workspace_(engine_),
        file_(std::move(file)),
        text_(text),
        positions_(text_) {}

  // Runs one case; prints a line per broken condition; returns whether every condition held.
  bool run(const Case& c) {
    if (c.membership) {
      const double value = fuzzy::membership(*c.shape, c.x);
      bool ok = true;
      for (const Check& check : c.checks)
        if (!check.condition.holds(value)) {
          fail(c, check, check.label + " = " + number(value) + ", expected " + check.condition.text);
          ok = false;
        }
      return ok;
    }
    const std::size_t steps = c.sweep ? c.sweep->steps : 1;
    std::vector<std::vector<double>> values(c.checks.size(), std::vector<double>(steps));
    std::vector<std::vector<double>> points(steps, c.inputs);
    for (std::size_t k = 0; k < steps; ++k) {
      if (c.sweep) {
        const double t = static_cast<double>(k) / static_cast<double>(steps - 1);
        points[k][c.sweep->input] =
            k + 1 == steps ? c.sweep->to : c.sweep->from + t * (c.sweep->to - c.sweep->from);
      }
      workspace_.reset();  // every evaluation starts fresh: no lock-previous memory between cases
      std::vector<double> outputs(model_.outputs.size());
      fuzzy::evaluate(engine_, points[k], workspace_, outputs, trace_);
      for (std::size_t j = 0; j < c.checks.size(); ++j) {
        const Check& check = c.checks[j];
        values[j][k] =
            check.target == Check::Target::Output ? outputs[check.output] : rule_degree(check.rule);
      }
    }
    bool ok = true;
    for (std::size_t j = 0; j < c.checks.size(); ++j) {
      const Check& check = c.checks[j];
      const Condition& condition = check.condition;
      if (condition.sequence()) {
        for (std::size_t k = 1; k < steps; ++k)
          if (!condition.holds(values[j][k - 1], values[j][k])) {
            const std::string& input = model_.inputs[c.sweep->input].name;
            fail(c, check,
                 check.label + " goes from " + number(values[j][k - 1]) + " to " + number(values[j][k]) +
                     " between " + input + "=" + number(points[k - 1][c.sweep->input]) + " and " + input +
                     "=" + number(points[k][c.sweep->input]) + ", expected " + condition.text +
                     " (inputs: " + inputs_text(model_, points[k]) + ")");
            ok = false;
            break;  // the first violation of each condition is enough to go on
          }
        continue;
      }
      for (std::size_t k = 0; k < steps; ++k)
        if (!condition.holds(values[j][k])) {
          std::string where;
          if (c.sweep)
            where = " at step " + std::to_string(k + 1) + " of " + std::to_string(steps) + " (" +
                    model_.inputs[c.sweep->input].name + "=" + number(points[k][c.sweep->input]) + ")";
          fail(c, check,
               check.label + " = " + number(values[j][k]) + where + ", expected " + condition.text +
                   " (inputs: " + inputs_text(model_, points[k]) + ")");
          ok = false;
          break;
        }
    }
    return ok;
  }

 private:
  double rule_degree(const fuzzy::RuleRef& rule) const {
    for (const fuzzy::RuleTrace& r : trace_.rules)
      if (r.block == rule.block && r.rule == rule.rule) return r.activation_degree;
    return std::nan("");
  }

  void fail(const Case& c, const Check& check, const std::string& what) {
    std::string location = file_;
    if (const auto offset = positions_.value_offset(check.pointer)) {
      const dsl::SourcePosition at = dsl::position_of(text_, *offset);
      location += ":" + std::to_string(at.line) + ":" + std::to_string(at.column);
    }
    std::cerr << location << ": case " << c.number << " \"" << c.name << "\": " << what << "\n";
  }

  const fuzzy::EngineModel& model_;
  fuzzy::Engine engine_;
  fuzzy::Workspace workspace_;
  fuzzy::Trace trace_;
  std::string file_;
  const std::string& text_;
  common::JsonIndex positions_;  // views text_
};

struct TestMfOptions {
  std::string rulebase;
  std::string expectations;
};

int run_test_mf(const TestMfOptions& options) {
  const auto rulebase = load_rulebase_or_report(options.rulebase, std::cerr);
  if (!rulebase) return kFailure;
  const fuzzy::EngineModel& model = *rulebase->model;

  const auto file_error = [&](const std::string& message) {
    std::cerr << options.expectations << ": error: " << message << "\n";
    return kFailure;
  };
  // The shared reader: refuses a missing file, a directory and more than 16 MiB (before and
  // while reading), then JSON nested deeper than common::kMaxJsonDepth before parsing.
  common::TextFile file =
      common::read_text_file(options.expectations, common::kMaxTextFileBytes, "expectations file");
  if (!file.ok()) {
    std::cerr << dsl::format(*file.error);
    return kFailure;
  }
  const std::string& text = file.text;
  if (text.find('\0') != std::string::npos) return file_error("a binary file, not JSON");
  auto parsed = common::detail::parse_json<json>(text, options.expectations);
  if (!parsed.ok()) {
    std::cerr << dsl::format(*parsed.error);
    return kFailure;
  }
  const json& root = *parsed.document;
  Expectations expectations = ExpectationReader(model, options.expectations, text).read(root);
  if (!expectations.errors.empty()) {
    std::cerr << dsl::format(expectations.errors);
    std::cerr << "test-mf: " << options.expectations << " is invalid (" << expectations.errors.size()
              << (expectations.errors.size() == 1 ? " error" : " errors") << "); no case was run\n";
    return kFailure;
  }
  CaseRunner runner(model, options.expectations, text);
  std::size_t failed = 0;
  for (const Case& c : expectations.cases) failed += runner.run(c) ? 0 : 1;
  const std::size_t total = expectations.cases.size();
  std::cout << "test-mf: " << (total - failed) << " of " << total << " cases passed";
  if (failed > 0) std::cout << ", " << failed << " failed";
  std::cout << "\n";
  return failed == 0 ? kSuccess : kFailure;
}

const CommandRegistration registration{Command{
    "test-mf", "Check a rulebase against data-driven expectations (membership functions and engine cases)",
    25, [](CLI::App& sub) -> Runner {
      auto options = std::make_shared<TestMfOptions>();
      sub.add_option("RULEBASE", options->rulebase, "Rulebase file (.fll, .json, .fis, .fcl)")->required();
      sub.add_option("EXPECTATIONS", options->expectations,
                     "Expectations file (.json, format: docs/test-mf.md)")
          ->required();
      sub.footer("Exit status: 0 every case passed, 1 a case failed or a file is invalid, 2 usage error.");
      return [options] { return run_test_mf(*options); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
