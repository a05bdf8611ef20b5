// SPDX-License-Identifier: GPL-3.0-or-later
// The evaluation under MATLAB/Octave semantics (a model read from a .fis file): what evalfis of
// Octave's fuzzy-logic-toolkit 0.4.6 computes, as docs/engine.md describes it and
// fuzzy_engine/matlab.cpp implements it: firing strengths as one fold of the rule's connective
// over its propositions (no 1e-6 threshold: any non-zero strength fires), Mamdani outputs over
// 101 points linspace(min, max, 101) with one column per rule (the one-column quirk included),
// defuzz.m's methods (the bisector's index result included), Sugeno singletons sorted, merged
// and averaged. The output terms' 101-point rows are sampled here, with the toolkit's formulas.
#include <cmath>
#include <map>
#include <stdexcept>
#include <variant>

#include "export_c/detail/generator.hpp"
#include "export_c/detail/terms.hpp"
#include "fuzzy_engine/detail/matlab.hpp"
#include "fuzzy_engine/membership.hpp"
#include "fuzzy_engine/operators.hpp"

namespace fuzzynav::export_c::detail {
namespace {

using namespace fuzzy;

constexpr int kPoints = 101;  // evalfis's default number of points

bool is_integral(DefuzzifierKind kind) {
  return kind != DefuzzifierKind::WeightedAverage && kind != DefuzzifierKind::WeightedSum;
}

// linspace(base, limit, n) as the toolkit computes it (fuzzy_engine/matlab.cpp).
std::vector<double> linspace(double base, double limit, int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  const double delta = base == limit ? 0.0 : (limit - base) / (n - 1);
  x.front() = base;
  for (int i = 1; i < n - 1; ++i) x[static_cast<std::size_t>(i)] = base + i * delta;
  x.back() = limit;
  return x;
}

// A fold of the toolkit's vector norms (a rule's connective over its propositions, or the
// aggregation over the rules' columns at one point), written as statements on a state
// variable: the same initial values, the same operations in the same order.
class FoldWriter {
 public:
  FoldWriter(bool connect_or, TNorm t, SNorm s, const std::string& state, const Scalar& scalar,
             Helpers& helpers)
      : or_(connect_or), t_(t), s_(s), state_(state), sc_(scalar), h_(helpers) {}

  bool drastic() const { return or_ ? s_ == SNorm::DrasticSum : t_ == TNorm::DrasticProduct; }

  // Adds operand `y` (an expression evaluated once: pass a variable or a cheap expression).
  void add(std::vector<std::string>& lines, const std::string& indent, const std::string& y) {
    const std::string& s = state_;
    const bool first = empty_;
    empty_ = false;
    if (drastic()) {
      lines.push_back(indent + s + "_low = " + (first ? y : call(h_, "fz_min", s + "_low", y)) + ";");
      lines.push_back(indent + s + "_high = " + (first ? y : call(h_, "fz_max", s + "_high", y)) + ";");
      return;
    }
    std::string next;
    if (or_) {
      switch (s_) {
        case SNorm::Maximum:  // from NaN: max(NaN, y) is y
          next = first ? y : call(h_, "fz_max", s, y);
          break;
        case SNorm::UnboundedSum:
          next = (first ? sc_.literal(0.0) : s) + " + " + y;
          break;
        case SNorm::AlgebraicSum:
          next = call(h_, "fz_s_algebraic", first ? sc_.literal(0.0) : s, y);
          break;
        case SNorm::BoundedSum:
          next = call(h_, "fz_s_bounded", first ? sc_.literal(0.0) : s, y);
          break;
        case SNorm::EinsteinSum:
          next = call(h_, "fz_s_einstein", first ? sc_.literal(0.0) : s, y);
          break;
        case SNorm::HamacherSum:
          next = call(h_, "fz_m_fold_hamacher_sum", first ? sc_.literal(0.0) : s, y);
          break;
        default:  // not in the toolkit: fuzzylite's, from the first operand
          next = first ? y : call(h_, snorm_helper(s_), s, y);
          break;
      }
    } else {
      switch (t_) {
        case TNorm::Minimum:
          next = first ? y : call(h_, "fz_min", s, y);
          break;
        case TNorm::AlgebraicProduct:
          next = (first ? sc_.literal(1.0) : s) + " * " + y;
          break;
        case TNorm::BoundedDifference:
          next = call(h_, "fz_t_bounded_difference", first ? sc_.literal(1.0) : s, y);
          break;
        case TNorm::EinsteinProduct:
          next = call(h_, "fz_t_einstein", first ? sc_.literal(1.0) : s, y);
          break;
        case TNorm::HamacherProduct:
          next = call(h_, "fz_m_fold_hamacher_product", first ? sc_.literal(1.0) : s, y);
          break;
        default:
          next = first ? y : call(h_, tnorm_helper(t_), s, y);
          break;
      }
    }
    lines.push_back(indent + s + " = " + next + ";");
  }

  // The fold's result (after at least one add()).
  std::string result() const {
    const std::string& s = state_;
    if (or_ && s_ == SNorm::DrasticSum)
      return "(" + s + "_low == " + sc_.literal(0.0) + " ? " + s + "_high : " + sc_.literal(1.0) + ")";
    if (!or_ && t_ == TNorm::DrasticProduct)
      return "(" + s + "_high == " + sc_.literal(1.0) + " ? " + s + "_low : " + sc_.literal(0.0) + ")";
    return s;
  }

  // The fold of no operand: the initial state (evalfis over an empty rule list).
  double empty_result() const {
    if (drastic()) return or_ ? 0.0 : 1.0;
    if (or_) return s_ == SNorm::Maximum ? NAN : 0.0;
    return t_ == TNorm::Minimum ? NAN : 1.0;
  }

  // The declaration of the state variable(s).
  std::string declaration() const {
    return drastic() ? sc_.type() + " " + state_ + "_low, " + state_ + "_high;"
                     : sc_.type() + " " + state_ + ";";
  }

 private:
  bool or_;
  TNorm t_;
  SNorm s_;
  std::string state_;
  const Scalar& sc_;
  Helpers& h_;
  bool empty_ = true;
};

// The toolkit's implication of one sample: `degree` (a rule's strength) and `mu` (the term).
std::string implication(Helpers& h, TNorm t, const std::string& degree, const std::string& mu) {
  switch (t) {
    case TNorm::Minimum:
      return call(h, "fz_min", degree, mu);
    case TNorm::AlgebraicProduct:
      return mu + " * " + degree;
    case TNorm::BoundedDifference:
      return call(h, "fz_t_bounded_difference", degree, mu);
    case TNorm::DrasticProduct:
      return call(h, "fz_m_drastic_product", degree, mu);
    case TNorm::EinsteinProduct:
      return call(h, "fz_t_einstein", degree, mu);
    case TNorm::HamacherProduct:
      return call(h, "fz_m_hamacher_product", degree, mu);
    default:
      return call(h, tnorm_helper(t), degree, mu);
  }
}

// Merging two Sugeno singletons at the same location: the S-norm's scalar form.
std::string merge(Helpers& h, SNorm s, const std::string& a, const std::string& b) {
  switch (s) {
    case SNorm::HamacherSum:
      return call(h, "fz_m_hamacher_sum", a, b);
    case SNorm::DrasticSum:
      return call(h, "fz_m_drastic_sum", a, b);
    default:
      return call(h, snorm_helper(s), a, b);
  }
}

class Writer {
 public:
  Writer(const EngineModel& model, const Scalar& scalar, Helpers& helpers)
      : m_(model), s_(scalar), h_(helpers), input_used_(model.inputs.size(), false) {}

  Evaluation run() {
    for (std::size_t b = 0; b < m_.rule_blocks.size(); ++b) {
      const RuleBlock& block = m_.rule_blocks[b];
      for (std::size_t r = 0; r < block.rules.size(); ++r)
        rules_.push_back({b, r, block.enabled && block.rules[r].enabled, ""});
    }
    for (std::size_t o = 0; o < m_.outputs.size(); ++o) write_output(o);
    Evaluation e;
    e.definitions = definitions_;
    e.body = input_statements(m_, input_used_, s_, h_);
    e.body.push_back("");
    e.body.push_back("/* Firing strengths: weight x the rule's connective folded over its propositions. */");
    e.body.insert(e.body.end(), strengths_.begin(), strengths_.end());
    e.body.push_back("");
    e.body.insert(e.body.end(), outputs_.begin(), outputs_.end());
    e.body.push_back("(void)state;  /* evalfis has no lock-previous */");
    e.stack_doubles = stack_;
    return e;
  }

 private:
  struct RuleRef {
    std::size_t block = 0, rule = 0;
    bool active = false;  // false: a disabled rule or block, whose strength is 0
    std::string degree;   // the strength's variable, once an output reads it
  };

  // The variable of rule k's strength (written the first time an output needs it).
  std::string strength(std::size_t k) {
    RuleRef& ref = rules_[k];
    if (ref.degree.empty()) ref.degree = degree(ref.block, ref.rule, k);
    return ref.degree;
  }

  std::string L(double v) const { return s_.literal(v); }
  std::string T() const { return s_.type(); }

  std::string input_mf(std::size_t i, std::size_t t) {
    const auto key = std::make_pair(i, t);
    if (auto it = input_mf_.find(key); it != input_mf_.end()) return it->second;
    const std::string name = h_.local("mf_") + std::to_string(i) + "_" + std::to_string(t);
    const InputVariable& in = m_.inputs[i];
    definitions_ +=
        matlab_membership_function(
            in.terms[t].shape, name,
            "input " + in.name + ", term " + in.terms[t].name + ": " + term_text(in.terms[t].shape), s_, h_) +
        "\n";
    input_mf_.emplace(key, name);
    return name;
  }

  // The toolkit's hedges: powers on the membership (the one next to the term first).
  std::string hedged(const std::vector<Hedge>& hedges, std::string mu) {
    for (std::size_t k = hedges.size(); k-- > 0;) {
      switch (hedges[k]) {
        case Hedge::Not:
          mu = L(1.0) + " - " + mu;
          break;
        case Hedge::Somewhat:
          mu = s_.fn("pow") + "(" + mu + ", " + L(0.5) + ")";
          break;
        case Hedge::Very:
          mu = s_.fn("pow") + "(" + mu + ", " + L(2.0) + ")";
          break;
        case Hedge::Extremely:
          mu = s_.fn("pow") + "(" + mu + ", " + L(3.0) + ")";
          break;
        default:
          mu = call(h_, hedge_helper(hedges[k]), mu);
          break;
      }
      mu = "(" + mu + ")";
    }
    return mu;
  }

  // The strength of rule r of block b (the k-th rule overall) as a variable d<k>.
  std::string degree(std::size_t b, std::size_t r, std::size_t k) {
    const RuleBlock& block = m_.rule_blocks[b];
    const Rule& rule = block.rules[r];
    const std::string name = "d" + std::to_string(k);
    bool connect_or = false;
    for (const AntecedentNode& node : rule.antecedent)
      connect_or = connect_or || node.kind == AntecedentNode::Kind::Or;
    FoldWriter fold(connect_or, block.conjunction.value_or(TNorm::Minimum),
                    block.disjunction.value_or(SNorm::Maximum), "s", s_, h_);
    std::vector<std::string>& out = strengths_;
    out.push_back("/* rule " + std::to_string(k + 1) + ": " + comment_text(rule.text) + " */");
    out.push_back(T() + " " + name + ";");
    out.push_back("{");
    out.push_back("  " + fold.declaration());
    for (const AntecedentNode& node : rule.antecedent) {
      if (node.kind != AntecedentNode::Kind::Proposition) continue;
      const Proposition& p = rule.propositions[static_cast<std::size_t>(node.proposition)];
      const InputVariable& in = m_.inputs[static_cast<std::size_t>(p.variable)];
      const bool any = p.term == kNoTerm || (!p.hedges.empty() && p.hedges.back() == Hedge::Any);
      std::string mu;
      if (!in.enabled || any) {
        mu = L(in.enabled ? 1.0 : 0.0);  // the toolkit's "don't care"; 0 for a disabled input
      } else {
        const auto i = static_cast<std::size_t>(p.variable);
        input_used_[i] = true;
        mu = hedged(p.hedges, input_mf(i, static_cast<std::size_t>(p.term)) + "(" + input_variable(i) + ")");
      }
      fold.add(out, "  ", mu);
    }
    const std::string result = fold.result();
    out.push_back("  " + name + " = " + (rule.weight == 1.0 ? result : L(rule.weight) + " * " + result) +
                  ";");
    out.push_back("}");
    ++stack_;
    return name;
  }

  // A consequent's row: the term (hedges applied) at the output's 101 points.
  std::string row(std::size_t o, const Proposition& p, const std::vector<double>& x) {
    const OutputVariable& out = m_.outputs[o];
    const TermShape& shape = out.terms[static_cast<std::size_t>(p.term)].shape;
    std::vector<double> values;
    for (int i = 0; i < kPoints; ++i) {
      double mu = fuzzy::detail::matlab_membership(shape, x[static_cast<std::size_t>(i)], x[1] - x[0]);
      for (std::size_t h = p.hedges.size(); h-- > 0;) mu = fuzzy::detail::matlab_hedge(p.hedges[h], mu);
      values.push_back(mu);
    }
    const std::string name = h_.local("row") + std::to_string(o) + "_" + std::to_string(rows_++);
    definitions_ += "/* output " + comment_text(out.name) + ", term " +
                    comment_text(out.terms[static_cast<std::size_t>(p.term)].name) +
                    (p.hedges.empty() ? "" : " (hedged)") + " at its 101 points */\n";
    definitions_ += "static const " + T() + " " + name + "[" + std::to_string(kPoints) +
                    "] = " + array_initializer(s_, values, 4, "    ") + ";\n\n";
    return name;
  }

  void write_output(std::size_t o) {
    const OutputVariable& out = m_.outputs[o];
    const std::string index = std::to_string(o);
    std::vector<std::string>& L_ = outputs_;
    L_.push_back("/* Output " + index + ": " + comment_text(out.name) + " */");
    if (!out.enabled || !out.defuzzifier) {
      L_.push_back("outputs[" + index + "] = NAN;  /* " +
                   std::string(out.enabled ? "no defuzzifier" : "disabled") + " */");
      return;
    }
    L_.push_back("{");
    L_.push_back("  " + T() + " value;");
    if (is_integral(out.defuzzifier->kind))
      write_mamdani(o);
    else
      write_sugeno(o);
    if (out.lock_range)
      L_.push_back("  value = " + h_.use("fz_bound") + "(value, " + L(out.minimum) + ", " + L(out.maximum) +
                   ");");
    L_.push_back("  outputs[" + index + "] = value;");
    L_.push_back("}");
  }

  void write_mamdani(std::size_t o) {
    const OutputVariable& out = m_.outputs[o];
    std::vector<std::string>& L_ = outputs_;
    const std::vector<double> x = std::isfinite(out.minimum) && std::isfinite(out.maximum)
                                      ? linspace(out.minimum, out.maximum, kPoints)
                                      : std::vector<double>(kPoints, NAN);
    // One column per rule (zeros where the rule does not fire or says nothing about this
    // output), or per consequent where a rule has several on this output.
    struct Column {
      std::string degree;  // empty: a column of zeros
      std::string row;
      TNorm implication = TNorm::Minimum;
    };
    std::vector<Column> columns;
    for (std::size_t k = 0; k < rules_.size(); ++k) {
      const RuleRef& ref = rules_[k];
      const RuleBlock& block = m_.rule_blocks[ref.block];
      const Rule& rule = block.rules[ref.rule];
      bool mentioned = false;
      for (const Proposition& p : rule.consequents) {
        if (static_cast<std::size_t>(p.variable) != o) continue;
        mentioned = true;
        if (!ref.active)
          columns.push_back({});
        else
          columns.push_back({strength(k), row(o, p, x), block.implication.value_or(TNorm::Minimum)});
      }
      if (!mentioned) columns.push_back({});
    }
    const std::string xs = h_.local("points") + std::to_string(o);
    definitions_ += "/* output " + comment_text(out.name) + ": linspace(min, max, 101) */\n";
    definitions_ += "static const " + T() + " " + xs + "[" + std::to_string(kPoints) +
                    "] = " + array_initializer(s_, x, 4, "    ") + ";\n\n";
    const SNorm aggregation = out.aggregation.value_or(SNorm::Maximum);
    const bool scratch = out.defuzzifier->kind == DefuzzifierKind::Centroid ||
                         out.defuzzifier->kind == DefuzzifierKind::Bisector;
    L_.push_back("  " + T() + " y[" + std::to_string(kPoints) + "]" +
                 (scratch ? ", scratch[" + std::to_string(kPoints) + "]" : std::string()) + ";");
    L_.push_back("  int i;");
    stack_ += (scratch ? 2 : 1) * kPoints;
    const auto column_value = [&](const Column& c) {
      if (c.degree.empty()) return L(0.0);
      return "(" + c.degree + " != " + L(0.0) + " ? " +
             implication(h_, c.implication, c.degree, c.row + "[i]") + " : " + L(0.0) + ")";
    };
    if (columns.empty()) {
      const FoldWriter fold(true, TNorm::Minimum, aggregation, "a", s_, h_);
      L_.push_back("  for (i = 0; i < " + std::to_string(kPoints) +
                   "; ++i) y[i] = " + L(fold.empty_result()) + ";  /* no rules */");
    } else if (columns.size() == 1) {
      // The toolkit's aggregation of a single column reduces over the points instead (a row
      // vector given to max/sum/...): every point then carries that one value.
      FoldWriter fold(true, TNorm::Minimum, aggregation, "a", s_, h_);
      L_.push_back("  {");
      L_.push_back("    " + fold.declaration());
      L_.push_back("    " + T() + " v;");
      // The first point starts the fold, the others continue it.
      L_.push_back("    i = 0;");
      L_.push_back("    v = " + column_value(columns.front()) + ";");
      fold.add(L_, "    ", "v");
      L_.push_back("    for (i = 1; i < " + std::to_string(kPoints) + "; ++i) {");
      L_.push_back("      v = " + column_value(columns.front()) + ";");
      fold.add(L_, "      ", "v");
      L_.push_back("    }");
      L_.push_back("    for (i = 0; i < " + std::to_string(kPoints) + "; ++i) y[i] = " + fold.result() + ";");
      L_.push_back("  }");
    } else {
      L_.push_back("  for (i = 0; i < " + std::to_string(kPoints) + "; ++i) {");
      FoldWriter fold(true, TNorm::Minimum, aggregation, "a", s_, h_);
      L_.push_back("    " + fold.declaration());
      for (const Column& c : columns) fold.add(L_, "    ", column_value(c));
      L_.push_back("    y[i] = " + fold.result() + ";");
      L_.push_back("  }");
    }
    defuzzify(o, xs);
  }

  // defuzz.m, method by method, over y[] and the points xs[].
  void defuzzify(std::size_t o, const std::string& xs) {
    const OutputVariable& out = m_.outputs[o];
    std::vector<std::string>& L_ = outputs_;
    const std::string n = std::to_string(kPoints);
    switch (out.defuzzifier->kind) {
      case DefuzzifierKind::Centroid:
        L_.push_back("  for (i = 0; i < " + n + "; ++i) scratch[i] = " + xs + "[i] * y[i];");
        L_.push_back("  value = " + h_.use("fz_m_trapz") + "(" + xs + ", scratch, " + n + ") / " +
                     h_.use("fz_m_trapz") + "(" + xs + ", y, " + n + ");");
        return;
      case DefuzzifierKind::Bisector:
        // The toolkit's binary search, which returns the INDEX (1..101) of the point where it
        // stops, not an x value (fuzzy-logic-toolkit 0.4.6; reproduced).
        L_.push_back("  {");
        L_.push_back("    const " + T() + " half_area = " + h_.use("fz_m_trapz") + "(" + xs + ", y, " + n +
                     ") / " + L(2.0) + ";");
        L_.push_back("    int upper = " + n + ", lower = 1, count = 1, midpoint = 0;");
        L_.push_back("    while (lower <= upper && count++ < " + n + ") {");
        L_.push_back("      midpoint = (int)" + s_.fn("round") + "((lower + upper) / " + L(2.0) + ");");
        L_.push_back("      for (i = 0; i < " + n + "; ++i) scratch[i] = (i < midpoint ? " + L(1.0) + " : " +
                     L(0.0) + ") * y[i];");
        L_.push_back("      if (" + h_.use("fz_m_trapz") + "(" + xs + ", scratch, " + n +
                     ") - half_area > 0)");
        L_.push_back("        upper = midpoint;");
        L_.push_back("      else");
        L_.push_back("        lower = midpoint;");
        L_.push_back("    }");
        L_.push_back("    value = midpoint;");
        L_.push_back("  }");
        return;
      case DefuzzifierKind::MeanOfMaximum:
      case DefuzzifierKind::SmallestOfMaximum:
      case DefuzzifierKind::LargestOfMaximum: {
        L_.push_back("  {");
        L_.push_back("    " + T() + " max_y = NAN;");
        L_.push_back("    for (i = 0; i < " + n + "; ++i) max_y = " + call(h_, "fz_max", "max_y", "y[i]") +
                     ";");
        if (out.defuzzifier->kind == DefuzzifierKind::MeanOfMaximum) {
          L_.push_back("    {");
          L_.push_back("      " + T() + " weighted = " + L(0.0) + ", count = " + L(0.0) + ", at_max;");
          L_.push_back("      for (i = 0; i < " + n + "; ++i) {");
          L_.push_back("        at_max = y[i] == max_y ? " + L(1.0) + " : " + L(0.0) + ";");
          L_.push_back("        weighted += " + xs + "[i] * at_max;");
          L_.push_back("        count += at_max;");
          L_.push_back("      }");
          L_.push_back("      value = weighted / count;");
          L_.push_back("    }");
        } else {
          const bool smallest = out.defuzzifier->kind == DefuzzifierKind::SmallestOfMaximum;
          L_.push_back("    value = NAN;");
          L_.push_back("    for (i = 0; i < " + n + "; ++i)");
          L_.push_back("      value = " +
                       call(h_, smallest ? "fz_min" : "fz_max", "value",
                            "(y[i] == max_y ? " + xs + "[i] * " + L(1.0) + " : NAN)") +
                       ";");
        }
        L_.push_back("  }");
        return;
      }
      default:
        throw std::logic_error("export_c: not an integral defuzzifier");
    }
  }

  // The value of a Constant or Linear term, marking the inputs a Linear term reads as used.
  std::string value_of(const TermShape& shape) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < m_.inputs.size(); ++i) names.push_back(input_variable(i));
    if (const auto* linear = std::get_if<Linear>(&shape))
      for (std::size_t i = 0; i < m_.inputs.size() && i < linear->coefficients.size(); ++i)
        input_used_[i] = true;
    return term_value(shape, names, s_);
  }

  // A Sugeno consequent's hedge applies to the firing strength: h^(1/power), or 1 - h.
  std::string sugeno_hedged(const std::vector<Hedge>& hedges, std::string h) {
    for (std::size_t k = hedges.size(); k-- > 0;) {
      switch (hedges[k]) {
        case Hedge::Not:
          h = L(1.0) + " - " + h;
          break;
        case Hedge::Somewhat:
          h = s_.fn("pow") + "(" + h + ", " + L(1.0 / 0.5) + ")";
          break;
        case Hedge::Very:
          h = s_.fn("pow") + "(" + h + ", " + L(1.0 / 2.0) + ")";
          break;
        case Hedge::Extremely:
          h = s_.fn("pow") + "(" + h + ", " + L(1.0 / 3.0) + ")";
          break;
        default:
          h = call(h_, hedge_helper(hedges[k]), h);
          break;
      }
      h = "(" + h + ")";
    }
    return h;
  }

  void write_sugeno(std::size_t o) {
    const OutputVariable& out = m_.outputs[o];
    std::vector<std::string>& L_ = outputs_;
    // One singleton per rule and consequent on this output (zero for a rule that does not fire
    // or says nothing about it), in rule order.
    std::vector<std::string> fill;
    std::size_t k = 0;
    for (std::size_t q = 0; q < rules_.size(); ++q) {
      const RuleRef& ref = rules_[q];
      const Rule& rule = m_.rule_blocks[ref.block].rules[ref.rule];
      bool mentioned = false;
      for (const Proposition& p : rule.consequents) {
        if (static_cast<std::size_t>(p.variable) != o) continue;
        mentioned = true;
        const std::string at = "[" + std::to_string(k++) + "]";
        if (!ref.active) {
          fill.push_back("  location" + at + " = " + L(0.0) + ";");
          fill.push_back("  height" + at + " = " + L(0.0) + ";");
          continue;
        }
        const TermShape& shape = out.terms[static_cast<std::size_t>(p.term)].shape;
        const std::string d = strength(q);
        fill.push_back("  if (" + d + " != " + L(0.0) + ") {");
        fill.push_back("    location" + at + " = " + value_of(shape) + ";");
        fill.push_back("    height" + at + " = " + sugeno_hedged(p.hedges, d) + ";");
        fill.push_back("  } else {");
        fill.push_back("    location" + at + " = " + L(0.0) + ";");
        fill.push_back("    height" + at + " = " + L(0.0) + ";");
        fill.push_back("  }");
      }
      if (!mentioned) {
        const std::string at = "[" + std::to_string(k++) + "]";
        fill.push_back("  location" + at + " = " + L(0.0) + ";");
        fill.push_back("  height" + at + " = " + L(0.0) + ";");
      }
    }
    if (k == 0) {  // no rules: no singletons
      L_.push_back("  value = " + L(out.defuzzifier->kind == DefuzzifierKind::WeightedSum ? 0.0 : NAN) +
                   ";  /* no rules */");
      return;
    }
    const std::string count = std::to_string(k);
    stack_ += 2 * k;
    const bool sum = out.defuzzifier->kind == DefuzzifierKind::WeightedSum;
    L_.push_back("  " + T() + " location[" + count + "], height[" + count + "], swap, weighted = " + L(0.0) +
                 (sum ? std::string() : ", weights = " + L(0.0)) + ";");
    L_.push_back("  int i, j;");
    L_.insert(L_.end(), fill.begin(), fill.end());
    L_.push_back("  /* Sorted by location, stably, NaN last (insertion sort, as the engine). */");
    L_.push_back("  for (i = 1; i < " + count + "; ++i)");
    L_.push_back("    for (j = i; j > 0; --j) {");
    L_.push_back("      if (!((location[j - 1] != location[j - 1] && location[j] == location[j]) ||");
    L_.push_back("            location[j] < location[j - 1]))");
    L_.push_back("        break;");
    L_.push_back("      swap = location[j - 1];");
    L_.push_back("      location[j - 1] = location[j];");
    L_.push_back("      location[j] = swap;");
    L_.push_back("      swap = height[j - 1];");
    L_.push_back("      height[j - 1] = height[j];");
    L_.push_back("      height[j] = swap;");
    L_.push_back("    }");
    L_.push_back("  /* Equal locations merged by the aggregation; zero heights dropped. */");
    L_.push_back("  for (i = 0; i + 1 < " + count + "; ++i)");
    L_.push_back("    if (location[i] == location[i + 1]) {");
    L_.push_back("      height[i + 1] = " +
                 merge(h_, out.aggregation.value_or(SNorm::Maximum), "height[i]", "height[i + 1]") + ";");
    L_.push_back("      height[i] = " + L(0.0) + ";");
    L_.push_back("    }");
    L_.push_back("  for (i = 0; i < " + count + "; ++i)");
    L_.push_back("    if (height[i] != " + L(0.0) + ") {");
    L_.push_back("      weighted += height[i] * location[i];");
    if (!sum) L_.push_back("      weights += height[i];");
    L_.push_back("    }");
    L_.push_back(out.defuzzifier->kind == DefuzzifierKind::WeightedSum ? "  value = weighted;"
                                                                       : "  value = weighted / weights;");
  }

  const EngineModel& m_;
  const Scalar& s_;
  Helpers& h_;
  std::vector<bool> input_used_;
  std::vector<RuleRef> rules_;
  std::string definitions_;
  std::vector<std::string> strengths_, outputs_;
  std::map<std::pair<std::size_t, std::size_t>, std::string> input_mf_;
  std::size_t rows_ = 0, stack_ = 0;
};

}  // namespace

Evaluation matlab_evaluation(const EngineModel& model, const Scalar& scalar, Helpers& helpers) {
  return Writer(model, scalar, helpers).run();
}

}  // namespace fuzzynav::export_c::detail
