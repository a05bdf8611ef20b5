// SPDX-License-Identifier: GPL-3.0-or-later
#include "model_compare.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <variant>

#include "fuzzy_engine/names.hpp"

namespace fuzzynav::test {
namespace {
using namespace fuzzynav::fuzzy;

bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || (a == b && std::signbit(a) == std::signbit(b));
}

std::string number(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

// A term's shape as "Type p1 p2 ...", with every field (height included).
std::string describe(const TermShape& shape) {
  std::string text(term_type_name(shape));
  std::visit(
      [&](const auto& t) {
        using T = std::decay_t<decltype(t)>;
        std::vector<double> p;
        if constexpr (std::is_same_v<T, Bell>)
          p = {t.center, t.width, t.slope, t.height};
        else if constexpr (std::is_same_v<T, Binary>)
          p = {t.start, t.direction, t.height};
        else if constexpr (std::is_same_v<T, Concave>)
          p = {t.inflection, t.end, t.height};
        else if constexpr (std::is_same_v<T, Constant>)
          p = {t.value};
        else if constexpr (std::is_same_v<T, Cosine>)
          p = {t.center, t.width, t.height};
        else if constexpr (std::is_same_v<T, Discrete>) {
          for (const auto& [x, y] : t.points) p.insert(p.end(), {x, y});
          p.push_back(t.height);
        } else if constexpr (std::is_same_v<T, Gaussian>)
          p = {t.mean, t.standard_deviation, t.height};
        else if constexpr (std::is_same_v<T, GaussianProduct>)
          p = {t.mean_a, t.standard_deviation_a, t.mean_b, t.standard_deviation_b, t.height};
        else if constexpr (std::is_same_v<T, Linear>)
          p = t.coefficients;
        else if constexpr (std::is_same_v<T, Function>) {
          // The formula as written and its program, step by step.
          text += " " + t.formula + " |";
          for (const FunctionStep& step : t.program) {
            p.push_back(static_cast<double>(step.op));
            p.push_back(static_cast<double>(step.index));
            p.push_back(step.value);
          }
        } else if constexpr (std::is_same_v<T, PiShape>)
          p = {t.bottom_left, t.top_left, t.top_right, t.bottom_right, t.height};
        else if constexpr (std::is_same_v<T, SigmoidDifference> || std::is_same_v<T, SigmoidProduct>)
          p = {t.left, t.rising, t.falling, t.right, t.height};
        else if constexpr (std::is_same_v<T, Sigmoid>)
          p = {t.inflection, t.slope, t.height};
        else if constexpr (std::is_same_v<T, Spike>)
          p = {t.center, t.width, t.height};
        else if constexpr (std::is_same_v<T, Trapezoid>)
          p = {t.vertex_a, t.vertex_b, t.vertex_c, t.vertex_d, t.height};
        else if constexpr (std::is_same_v<T, Triangle>)
          p = {t.vertex_a, t.vertex_b, t.vertex_c, t.height};
        else
          p = {t.start, t.end, t.height};
        for (double x : p) text += " " + number(x);
      },
      shape);
  return text;
}

bool same_shape(const TermShape& a, const TermShape& b) {
  if (a.index() != b.index()) return false;
  // describe() prints every field with 17 digits: equal text means equal doubles (or both NaN).
  return describe(a) == describe(b);
}

struct Comparer {
  std::string difference;
  bool compare_text = true;

  bool check(bool equal, const std::string& path, const std::string& a, const std::string& b) {
    if (!equal && difference.empty()) difference = path + ": " + a + " vs " + b;
    return equal;
  }
  void text(const std::string& path, const std::string& a, const std::string& b) {
    check(a == b, path, "'" + a + "'", "'" + b + "'");
  }
  void num(const std::string& path, double a, double b) { check(same(a, b), path, number(a), number(b)); }
  void flag(const std::string& path, bool a, bool b) {
    check(a == b, path, a ? "true" : "false", b ? "true" : "false");
  }
  template <typename T>
  void option(const std::string& path, const std::optional<T>& a, const std::optional<T>& b) {
    const auto show = [](const std::optional<T>& x) {
      return x ? std::string(name_of(*x)) : std::string("none");
    };
    check(a == b, path, show(a), show(b));
  }

  void terms(const std::string& path, const std::vector<Term>& a, const std::vector<Term>& b) {
    if (!check(a.size() == b.size(), path + ".size", std::to_string(a.size()), std::to_string(b.size())))
      return;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      text(p + ".name", a[i].name, b[i].name);
      check(same_shape(a[i].shape, b[i].shape), p + ".shape", describe(a[i].shape), describe(b[i].shape));
    }
  }

  template <typename V>
  void variable(const std::string& p, const V& a, const V& b) {
    text(p + ".name", a.name, b.name);
    text(p + ".description", a.description, b.description);
    flag(p + ".enabled", a.enabled, b.enabled);
    num(p + ".minimum", a.minimum, b.minimum);
    num(p + ".maximum", a.maximum, b.maximum);
    flag(p + ".lock_range", a.lock_range, b.lock_range);
    terms(p + ".terms", a.terms, b.terms);
  }

  void propositions(const std::string& path, const std::vector<Proposition>& a,
                    const std::vector<Proposition>& b) {
    if (!check(a.size() == b.size(), path + ".size", std::to_string(a.size()), std::to_string(b.size())))
      return;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      check(a[i].variable == b[i].variable, p + ".variable", std::to_string(a[i].variable),
            std::to_string(b[i].variable));
      check(a[i].term == b[i].term, p + ".term", std::to_string(a[i].term), std::to_string(b[i].term));
      check(a[i].hedges == b[i].hedges, p + ".hedges", std::to_string(a[i].hedges.size()) + " hedges",
            std::to_string(b[i].hedges.size()) + " hedges");
    }
  }

  void rule(const std::string& p, const Rule& a, const Rule& b) {
    if (compare_text) text(p + ".text", a.text, b.text);
    propositions(p + ".propositions", a.propositions, b.propositions);
    std::string pa, pb;
    for (const auto& n : a.antecedent)
      pa += n.kind == AntecedentNode::Kind::Proposition ? "p" + std::to_string(n.proposition) + " "
            : n.kind == AntecedentNode::Kind::And       ? "and "
                                                        : "or ";
    for (const auto& n : b.antecedent)
      pb += n.kind == AntecedentNode::Kind::Proposition ? "p" + std::to_string(n.proposition) + " "
            : n.kind == AntecedentNode::Kind::And       ? "and "
                                                        : "or ";
    check(pa == pb, p + ".antecedent", pa, pb);
    propositions(p + ".consequents", a.consequents, b.consequents);
    num(p + ".weight", a.weight, b.weight);
    flag(p + ".enabled", a.enabled, b.enabled);
  }

  void run(const EngineModel& a, const EngineModel& b) {
    text("name", a.name, b.name);
    text("description", a.description, b.description);
    check(a.semantics == b.semantics, "semantics", std::to_string(static_cast<int>(a.semantics)),
          std::to_string(static_cast<int>(b.semantics)));
    text("properties_json", a.properties_json, b.properties_json);
    if (check(a.inputs.size() == b.inputs.size(), "inputs.size", std::to_string(a.inputs.size()),
              std::to_string(b.inputs.size())))
      for (std::size_t i = 0; i < a.inputs.size(); ++i)
        variable("inputs[" + std::to_string(i) + "]", a.inputs[i], b.inputs[i]);
    if (check(a.outputs.size() == b.outputs.size(), "outputs.size", std::to_string(a.outputs.size()),
              std::to_string(b.outputs.size())))
      for (std::size_t i = 0; i < a.outputs.size(); ++i) {
        const std::string p = "outputs[" + std::to_string(i) + "]";
        const auto& x = a.outputs[i];
        const auto& y = b.outputs[i];
        variable(p, x, y);
        option(p + ".aggregation", x.aggregation, y.aggregation);
        check(x.defuzzifier.has_value() == y.defuzzifier.has_value(), p + ".defuzzifier",
              x.defuzzifier ? "set" : "none", y.defuzzifier ? "set" : "none");
        if (x.defuzzifier && y.defuzzifier) {
          check(x.defuzzifier->kind == y.defuzzifier->kind, p + ".defuzzifier.kind",
                std::string(name_of(x.defuzzifier->kind)), std::string(name_of(y.defuzzifier->kind)));
          check(x.defuzzifier->resolution == y.defuzzifier->resolution, p + ".defuzzifier.resolution",
                std::to_string(x.defuzzifier->resolution), std::to_string(y.defuzzifier->resolution));
          check(x.defuzzifier->weighted_type == y.defuzzifier->weighted_type,
                p + ".defuzzifier.weighted_type", std::string(name_of(x.defuzzifier->weighted_type)),
                std::string(name_of(y.defuzzifier->weighted_type)));
        }
        num(p + ".default_value", x.default_value, y.default_value);
        flag(p + ".lock_previous", x.lock_previous, y.lock_previous);
      }
    if (check(a.rule_blocks.size() == b.rule_blocks.size(), "rule_blocks.size",
              std::to_string(a.rule_blocks.size()), std::to_string(b.rule_blocks.size())))
      for (std::size_t i = 0; i < a.rule_blocks.size(); ++i) {
        const std::string p = "rule_blocks[" + std::to_string(i) + "]";
        const auto& x = a.rule_blocks[i];
        const auto& y = b.rule_blocks[i];
        text(p + ".name", x.name, y.name);
        text(p + ".description", x.description, y.description);
        flag(p + ".enabled", x.enabled, y.enabled);
        option(p + ".conjunction", x.conjunction, y.conjunction);
        option(p + ".disjunction", x.disjunction, y.disjunction);
        option(p + ".implication", x.implication, y.implication);
        check(x.activation.has_value() == y.activation.has_value(), p + ".activation",
              x.activation ? "set" : "none", y.activation ? "set" : "none");
        if (x.activation && y.activation) {
          check(x.activation->kind == y.activation->kind, p + ".activation.kind",
                std::string(name_of(x.activation->kind)), std::string(name_of(y.activation->kind)));
          check(x.activation->number_of_rules == y.activation->number_of_rules,
                p + ".activation.number_of_rules", std::to_string(x.activation->number_of_rules),
                std::to_string(y.activation->number_of_rules));
          num(p + ".activation.threshold", x.activation->threshold, y.activation->threshold);
          check(x.activation->comparison == y.activation->comparison, p + ".activation.comparison",
                std::string(name_of(x.activation->comparison)),
                std::string(name_of(y.activation->comparison)));
        }
        if (check(x.rules.size() == y.rules.size(), p + ".rules.size", std::to_string(x.rules.size()),
                  std::to_string(y.rules.size())))
          for (std::size_t r = 0; r < x.rules.size(); ++r)
            rule(p + ".rules[" + std::to_string(r) + "]", x.rules[r], y.rules[r]);
      }
  }
};
}  // namespace

std::string model_difference(const EngineModel& a, const EngineModel& b, bool compare_rule_text) {
  Comparer comparer;
  comparer.compare_text = compare_rule_text;
  comparer.run(a, b);
  return comparer.difference;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

}  // namespace fuzzynav::test
