// SPDX-License-Identifier: GPL-3.0-or-later
// MATLAB/Octave semantics: evalfis of Octave's fuzzy-logic-toolkit 0.4.6, step by step.
// The algorithm is the one the toolkit's documentation and private/*.m functions describe
// (fuzzify_input, eval_firing_strength, eval_rules_mamdani/sugeno, aggregate_output_*,
// defuzzify_output_*, defuzz); it is re-implemented here, and docs/engine.md lists where it
// departs from fuzzylite and from MATLAB. Not on the fast path: plain scalar loops.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <variant>

#include "fuzzy_engine/detail/compiled_engine.hpp"
#include "fuzzy_engine/fl_compare.hpp"
#include "fuzzy_engine/detail/matlab.hpp"
#include "fuzzy_engine/detail/term_membership.hpp"
#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/function.hpp"
#include "fuzzy_engine/membership.hpp"
#include "fuzzy_engine/names.hpp"
#include "fuzzy_engine/operators.hpp"

namespace fuzzynav::fuzzy::detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Octave's min and max of two values ignore a NaN, as fuzzylite's do.
double mmin(double a, double b) noexcept { return fl_min(a, b); }
double mmax(double a, double b) noexcept { return fl_max(a, b); }
double b01(bool b) noexcept { return b ? 1.0 : 0.0; }
double logistic(double a, double c, double x) noexcept { return 1.0 / (1.0 + std::exp(-a * (x - c))); }

// smf, zmf, pimf: piecewise, compared without tolerance; a NaN x falls through every
// comparison to the last branch.
double s_part(double x, double a, double b) noexcept {
  const double average = (a + b) / 2.0, width = b - a;
  if (x <= a) return 0.0;
  if (x <= average) return 2.0 * std::pow((x - a) / width, 2.0);
  if (x < b) return 1.0 - 2.0 * std::pow((x - b) / width, 2.0);
  return 1.0;
}
double z_part(double x, double a, double b) noexcept {
  const double average = (a + b) / 2.0, width = b - a;
  if (x <= a) return 1.0;
  if (x <= average) return 1.0 - 2.0 * std::pow((x - a) / width, 2.0);
  if (x < b) return 2.0 * std::pow((x - b) / width, 2.0);
  return 0.0;
}

[[noreturn]] void fail(const std::string& message) { throw CompileError(message); }

// The vector forms of the toolkit's norms (fold over a rule's antecedent degrees, or over
// the rules at one output point), with their initial values.
struct Fold {
  bool connect_or = false;
  TNorm t = TNorm::Minimum;
  SNorm s = SNorm::Maximum;
  double state = 0.0;
  double low = 0.0, high = 0.0;  // running min and max (drastic norms)
  bool empty = true;

  void start() noexcept {
    empty = true;
    low = high = kNaN;
    if (connect_or) {
      state = (s == SNorm::Maximum) ? kNaN : 0.0;
    } else {
      state = (t == TNorm::Minimum) ? kNaN : 1.0;
    }
  }

  void add(double y) noexcept {
    low = empty ? y : mmin(low, y);
    high = empty ? y : mmax(high, y);
    if (connect_or) {
      switch (s) {
        case SNorm::Maximum:
          state = mmax(state, y);
          break;
        case SNorm::UnboundedSum:
          state = state + y;
          break;
        case SNorm::AlgebraicSum:
          state = state + y - state * y;
          break;
        case SNorm::BoundedSum:
          state = mmin(1.0, state + y);
          break;
        case SNorm::EinsteinSum:
          state = (state + y) / (1.0 + state * y);
          break;
        case SNorm::HamacherSum:
          state = (state == 1.0 && y == 1.0) ? 1.0 : (state + y - 2.0 * state * y) / (1.0 - state * y);
          break;
        case SNorm::DrasticSum:
          break;  // from low/high
        default:
          state = empty ? y : snorm(s, state, y);
          break;  // not in the toolkit: fuzzylite's
      }
    } else {
      switch (t) {
        case TNorm::Minimum:
          state = mmin(state, y);
          break;
        case TNorm::AlgebraicProduct:
          state = state * y;
          break;
        case TNorm::BoundedDifference:
          state = mmax(0.0, state + y - 1.0);
          break;
        case TNorm::EinsteinProduct:
          state = (state * y) / (2.0 - (state + y - state * y));
          break;
        case TNorm::HamacherProduct:
          state = (state == 0.0 && y == 0.0) ? 0.0 : (state * y) / (state + y - state * y);
          break;
        case TNorm::DrasticProduct:
          break;
        default:
          state = empty ? y : tnorm(t, state, y);
          break;
      }
    }
    empty = false;
  }

  double result() const noexcept {
    if (connect_or && s == SNorm::DrasticSum) return empty ? 0.0 : (low == 0.0 ? high : 1.0);
    if (!connect_or && t == TNorm::DrasticProduct) return empty ? 1.0 : (high == 1.0 ? low : 0.0);
    return state;
  }
};

// The toolkit's implication of one sample: min and prod, else the T-norm's scalar form.
double implication(TNorm t, double degree, double mu) noexcept {
  switch (t) {
    case TNorm::Minimum:
      return mmin(degree, mu);
    case TNorm::AlgebraicProduct:
      return mu * degree;
    case TNorm::BoundedDifference:
      return mmax(0.0, degree + mu - 1.0);
    case TNorm::DrasticProduct:
      return mmax(degree, mu) == 1.0 ? mmin(degree, mu) : 0.0;
    case TNorm::EinsteinProduct:
      return (degree * mu) / (2.0 - (degree + mu - degree * mu));
    case TNorm::HamacherProduct:
      return (degree * mu) / (degree + mu - degree * mu);
    default:
      return tnorm(t, degree, mu);
  }
}

// Merging two singletons at the same location (Sugeno): 'sum', else the S-norm's scalar form.
double merge(SNorm s, double a, double b) noexcept {
  switch (s) {
    case SNorm::UnboundedSum:
      return a + b;
    case SNorm::Maximum:
      return mmax(a, b);
    case SNorm::AlgebraicSum:
      return a + b - a * b;
    case SNorm::BoundedSum:
      return mmin(1.0, a + b);
    case SNorm::EinsteinSum:
      return (a + b) / (1.0 + a * b);
    case SNorm::HamacherSum:
      return (a + b - 2.0 * a * b) / (1.0 - a * b);
    case SNorm::DrasticSum:
      return mmin(a, b) == 0.0 ? mmax(a, b) : 1.0;
    default:
      return snorm(s, a, b);
  }
}

double trapz(const double* x, const double* y, int n) noexcept {
  double sum = 0.0;
  for (int i = 0; i + 1 < n; ++i) sum += (x[i + 1] - x[i]) * (y[i] + y[i + 1]);
  return 0.5 * sum;
}

// defuzz.m, method by method. Note the toolkit's bisector returns the INDEX (1-based) of the
// point where its binary search stops, not an x value (a bug in 0.4.6, reproduced).
double defuzzify(DefuzzifierKind kind, const double* x, const double* y, int n, double* scratch) noexcept {
  switch (kind) {
    case DefuzzifierKind::Centroid: {
      for (int i = 0; i < n; ++i) scratch[i] = x[i] * y[i];
      return trapz(x, scratch, n) / trapz(x, y, n);
    }
    case DefuzzifierKind::Bisector: {
      const double half_area = trapz(x, y, n) / 2.0;
      int upper = n, lower = 1, count = 1, midpoint = 0;
      while (lower <= upper && count++ < n) {
        midpoint = static_cast<int>(std::round((lower + upper) / 2.0));
        for (int i = 0; i < n; ++i) scratch[i] = (i < midpoint ? 1.0 : 0.0) * y[i];
        const double error = trapz(x, scratch, n) - half_area;
        if (error > 0)
          upper = midpoint;
        else
          lower = midpoint;
      }
      return midpoint;
    }
    case DefuzzifierKind::MeanOfMaximum:
    case DefuzzifierKind::SmallestOfMaximum:
    case DefuzzifierKind::LargestOfMaximum: {
      double max_y = kNaN;
      for (int i = 0; i < n; ++i) max_y = mmax(max_y, y[i]);
      if (kind == DefuzzifierKind::MeanOfMaximum) {
        double weighted = 0.0, count = 0.0;
        for (int i = 0; i < n; ++i) {
          const double at_max = b01(y[i] == max_y);
          weighted += x[i] * at_max;
          count += at_max;
        }
        return weighted / count;
      }
      double result = kNaN;
      for (int i = 0; i < n; ++i) {
        const double candidate = y[i] == max_y ? x[i] * 1.0 : kNaN;
        result =
            kind == DefuzzifierKind::SmallestOfMaximum ? mmin(result, candidate) : mmax(result, candidate);
      }
      return result;
    }
    default:
      return kNaN;
  }
}

bool is_integral(DefuzzifierKind kind) {
  return kind != DefuzzifierKind::WeightedAverage && kind != DefuzzifierKind::WeightedSum;
}

}  // namespace

double matlab_membership(const TermShape& shape, double x, double x_step) noexcept {
  return std::visit(
      [&](const auto& t) -> double {
        using T = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<T, Triangle>) {
          return t.height * mmax(0.0, mmin(mmin(1.0, (x - t.vertex_a) / (t.vertex_b - t.vertex_a)),
                                           (t.vertex_c - x) / (t.vertex_c - t.vertex_b)));
        } else if constexpr (std::is_same_v<T, Trapezoid>) {
          return t.height * mmax(0.0, mmin(mmin(1.0, (x - t.vertex_a) / (t.vertex_b - t.vertex_a)),
                                           (t.vertex_d - x) / (t.vertex_d - t.vertex_c)));
        } else if constexpr (std::is_same_v<T, Gaussian>) {
          return t.height *
                 std::exp((-std::pow(x - t.mean, 2.0)) / (2.0 * std::pow(t.standard_deviation, 2.0)));
        } else if constexpr (std::is_same_v<T, GaussianProduct>) {
          const double f1 = b01(x <= t.mean_a) * std::exp((-std::pow(x - t.mean_a, 2.0)) /
                                                          (2.0 * std::pow(t.standard_deviation_a, 2.0))) +
                            b01(x > t.mean_a);
          const double f2 = b01(x <= t.mean_b) +
                            b01(x > t.mean_b) * std::exp((-std::pow(x - t.mean_b, 2.0)) /
                                                         (2.0 * std::pow(t.standard_deviation_b, 2.0)));
          return t.height * (f1 * f2);
        } else if constexpr (std::is_same_v<T, Bell>) {
          return t.height * (1.0 / (1.0 + std::pow(std::fabs((x - t.center) / t.width), 2.0 * t.slope)));
        } else if constexpr (std::is_same_v<T, Sigmoid>) {
          return t.height * logistic(t.slope, t.inflection, x);
        } else if constexpr (std::is_same_v<T, SigmoidDifference>) {
          return t.height *
                 mmax(0.0, mmin(1.0, logistic(t.rising, t.left, x) - logistic(t.falling, t.right, x)));
        } else if constexpr (std::is_same_v<T, SigmoidProduct>) {
          // psigmf's `1 / A * 1 / B` is ((1 / A) * 1) / B.
          return t.height * ((1.0 / (1.0 + std::exp(-t.rising * (x - t.left))) * 1.0) /
                             (1.0 + std::exp(-t.falling * (x - t.right))));
        } else if constexpr (std::is_same_v<T, SShape>) {
          return t.height * s_part(x, t.start, t.end);
        } else if constexpr (std::is_same_v<T, ZShape>) {
          return t.height * z_part(x, t.start, t.end);
        } else if constexpr (std::is_same_v<T, PiShape>) {
          const double a = t.bottom_left, b = t.top_left, c = t.top_right, d = t.bottom_right;
          double y;
          if (x <= a)
            y = 0.0;
          else if (x <= (a + b) / 2.0)
            y = 2.0 * std::pow((x - a) / (b - a), 2.0);
          else if (x < b)
            y = 1.0 - 2.0 * std::pow((x - b) / (b - a), 2.0);
          else if (x <= c)
            y = 1.0;
          else if (x <= (c + d) / 2.0)
            y = 1.0 - 2.0 * std::pow((x - c) / (d - c), 2.0);
          else if (x < d)
            y = 2.0 * std::pow((x - d) / (d - c), 2.0);
          else
            y = 0.0;
          return t.height * y;
        } else if constexpr (std::is_same_v<T, Constant>) {
          // A Mamdani output `constant` MF: 1 at the points closer to the value than one step.
          return b01(std::fabs(t.value - x) < x_step);
        } else if constexpr (std::is_same_v<T, Linear>) {
          // A Mamdani output `linear` MF: first parameter times x plus the last.
          if (t.coefficients.empty()) return 0.0;
          const double a = t.coefficients.size() == 1 ? 0.0 : t.coefficients.front();
          return a * x + t.coefficients.back();
        } else if constexpr (std::is_same_v<T, Function>) {
          return evaluate_function(t.program, x, {}, {});  // refused by compile_matlab; for completeness
        } else {
          return membership_of(t, x);  // not a .fis type: fuzzylite's definition
        }
      },
      shape);
}

double matlab_hedge(Hedge h, double mu) noexcept {
  switch (h) {
    case Hedge::Not:
      return 1.0 - mu;
    case Hedge::Somewhat:
      return std::pow(mu, 0.5);
    case Hedge::Very:
      return std::pow(mu, 2.0);
    case Hedge::Extremely:
      return std::pow(mu, 3.0);
    default:
      return hedge(h, mu);
  }
}

namespace {

// A Sugeno consequent's hedge applies to the firing strength: h^(1/power), or 1 - h.
double sugeno_hedge(Hedge h, double height) noexcept {
  switch (h) {
    case Hedge::Not:
      return 1.0 - height;
    case Hedge::Somewhat:
      return std::pow(height, 1.0 / 0.5);
    case Hedge::Very:
      return std::pow(height, 1.0 / 2.0);
    case Hedge::Extremely:
      return std::pow(height, 1.0 / 3.0);
    default:
      return hedge(h, height);
  }
}

std::vector<double> linspace(double base, double limit, int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  const double delta = base == limit ? 0.0 : (limit - base) / (n - 1);
  x.front() = base;
  for (int i = 1; i < n - 1; ++i) x[static_cast<std::size_t>(i)] = base + i * delta;
  x.back() = limit;
  return x;
}

}  // namespace

void compile_matlab(CompiledEngine& e, MatlabData& data) {
  const EngineModel& model = e.model;
  for (std::size_t b = 0; b < model.rule_blocks.size(); ++b) {
    const RuleBlock& block = model.rule_blocks[b];
    if (block.activation && block.activation->kind != ActivationKind::General)
      fail("rule block '" + block.name + "': MATLAB/Octave semantics has no activation method " +
           std::string(name_of(block.activation->kind)) + " (only General)");
  }
  const auto refuse_functions = [](const auto& variable) {
    for (const Term& term : variable.terms)
      if (std::holds_alternative<Function>(term.shape))
        fail("variable '" + variable.name + "', term '" + term.name +
             "': MATLAB/Octave semantics has no Function term (a .fis file cannot hold one)");
  };
  for (const InputVariable& in : model.inputs) refuse_functions(in);
  for (const OutputVariable& out : model.outputs) refuse_functions(out);
  for (const RuleBlock& block : model.rule_blocks)
    for (const Rule& rule : block.rules)
      for (const Proposition& p : rule.propositions)
        if (p.kind == VariableKind::Output)
          fail("rule '" + rule.text +
               "': MATLAB/Octave semantics has no chained inference (an output variable in an antecedent)");
  for (const InputVariable& in : model.inputs)
    for (const Term& term : in.terms)
      if (std::holds_alternative<Constant>(term.shape) || std::holds_alternative<Linear>(term.shape))
        fail("input variable '" + in.name + "', term '" + term.name +
             "': constant and linear MFs are output MFs in MATLAB/Octave semantics");
  for (std::size_t o = 0; o < model.outputs.size(); ++o) {
    const OutputVariable& out = model.outputs[o];
    data.x.push_back(std::isfinite(out.minimum) && std::isfinite(out.maximum)
                         ? linspace(out.minimum, out.maximum, kMatlabPoints)
                         : std::vector<double>(kMatlabPoints, kNaN));
    if (out.defuzzifier && !is_integral(out.defuzzifier->kind))
      for (const Term& term : out.terms)
        if (!std::holds_alternative<Constant>(term.shape) && !std::holds_alternative<Linear>(term.shape))
          fail("output variable '" + out.name + "', term '" + term.name +
               "': a Sugeno output (weighted defuzzifier) takes constant and linear MFs only");
  }

  // Rules: the propositions in written order, one connective.
  for (const RuleSpec& rule : e.rules) {
    const Rule& source = model.rule_blocks[rule.block].rules[rule.index_in_block];
    MatlabRule m;
    m.proposition_begin = static_cast<std::uint32_t>(data.propositions.size());
    bool seen_and = false, seen_or = false;
    for (const AntecedentNode& node : source.antecedent) {
      if (node.kind == AntecedentNode::Kind::And) seen_and = true;
      if (node.kind == AntecedentNode::Kind::Or) seen_or = true;
      if (node.kind != AntecedentNode::Kind::Proposition) continue;
      const Proposition& p = source.propositions[static_cast<std::size_t>(node.proposition)];
      const InputVariable& in = model.inputs[static_cast<std::size_t>(p.variable)];
      MatlabProposition mp;
      mp.input = p.variable;
      const bool any = p.term == kNoTerm || (!p.hedges.empty() && p.hedges.back() == Hedge::Any);
      if (!in.enabled || any) {
        mp.term = -1;
        mp.constant = in.enabled ? 1.0 : 0.0;
      } else {
        mp.term = p.term;
        mp.hedge_begin = static_cast<std::uint32_t>(e.hedges.size());
        e.hedges.insert(e.hedges.end(), p.hedges.begin(), p.hedges.end());
        mp.hedge_count = static_cast<std::uint32_t>(p.hedges.size());
      }
      data.propositions.push_back(mp);
    }
    if (seen_and && seen_or)
      fail("rule '" + source.text +
           "': MATLAB/Octave semantics joins a rule's propositions with one connective, "
           "`and` or `or`, not both");
    m.connect_or = seen_or;
    m.proposition_count = static_cast<std::uint32_t>(data.propositions.size() - m.proposition_begin);
    data.rules.push_back(m);
  }

  // Consequent rows of Mamdani outputs: the term, hedges applied to it, at the 101 points.
  data.consequent_row.assign(e.consequents.size(), -1);
  for (std::size_t c = 0; c < e.consequents.size(); ++c) {
    const ConsequentSpec& consequent = e.consequents[c];
    const OutputSpec& out = e.outputs[static_cast<std::size_t>(consequent.output)];
    if (!out.has_defuzzifier || !is_integral(out.defuzzifier.kind)) continue;
    const std::vector<double>& x = data.x[static_cast<std::size_t>(consequent.output)];
    data.consequent_row[c] = static_cast<std::int64_t>(data.rows.size());
    const TermShape& shape = out.terms[static_cast<std::size_t>(consequent.term)];
    for (int i = 0; i < kMatlabPoints; ++i) {
      double mu = matlab_membership(shape, x[static_cast<std::size_t>(i)], x[1] - x[0]);
      for (std::uint32_t h = consequent.hedge_count; h-- > 0;)
        mu = matlab_hedge(e.hedges[consequent.hedge_begin + h], mu);
      data.rows.push_back(mu);
    }
  }

  // Workspace: the aggregated sets, and (Sugeno) one singleton per rule and consequent.
  data.reals_aggregated = e.reals_size;
  e.reals_size += e.outputs.size() * kMatlabPoints + kMatlabPoints;  // + scratch for defuzz
  data.singleton_capacity = e.rules.size() + e.consequents.size();
  data.reals_locations = e.reals_size;
  e.reals_size += e.outputs.size() * data.singleton_capacity;
  data.reals_heights = e.reals_size;
  e.reals_size += e.outputs.size() * data.singleton_capacity;
}

void evaluate_matlab(const CompiledEngine& e, double* reals, std::int32_t* ints,
                     std::span<const double> inputs, std::span<double> outputs) noexcept {
  const MatlabData& m = e.matlab;
  double* in = reals + e.reals_inputs;
  for (std::size_t i = 0; i < e.inputs.size(); ++i) {
    const double x = i < inputs.size() ? inputs[i] : kNaN;
    in[i] = e.inputs[i].lock_range ? fl_bound(x, e.inputs[i].minimum, e.inputs[i].maximum) : x;
  }
  // Firing strengths: weight x connective over the propositions' degrees.
  double* degree = reals + e.reals_rule_degree;
  std::int32_t* fired = ints + e.ints_rule_fired;
  for (std::size_t r = 0; r < e.rules.size(); ++r) {
    const RuleSpec& rule = e.rules[r];
    const BlockSpec& block = e.blocks[rule.block];
    const MatlabRule& mr = m.rules[r];
    degree[r] = 0.0;
    fired[r] = 0;
    if (!block.enabled || !rule.enabled) continue;
    Fold fold;
    fold.connect_or = mr.connect_or;
    fold.t = block.conjunction;
    fold.s = block.disjunction;
    fold.start();
    for (std::uint32_t k = 0; k < mr.proposition_count; ++k) {
      const MatlabProposition& p = m.propositions[mr.proposition_begin + k];
      double mu = p.constant;
      if (p.term >= 0) {
        const TermShape& shape =
            e.model.inputs[static_cast<std::size_t>(p.input)].terms[static_cast<std::size_t>(p.term)].shape;
        mu = matlab_membership(shape, in[p.input], 0.0);
        for (std::uint32_t h = p.hedge_count; h-- > 0;) mu = matlab_hedge(e.hedges[p.hedge_begin + h], mu);
      }
      fold.add(mu);
    }
    degree[r] = rule.weight * fold.result();
    fired[r] = degree[r] != 0.0;  // the toolkit's test: a NaN strength "fires"
  }

  const std::span<const double> input_values(in, e.inputs.size());
  double* scratch = reals + m.reals_aggregated + e.outputs.size() * kMatlabPoints;
  for (std::size_t o = 0; o < e.outputs.size(); ++o) {
    const OutputSpec& out = e.outputs[o];
    std::int32_t& count = ints[out.ints_activation_count];
    count = 0;
    double value = kNaN;
    if (!out.enabled || !out.has_defuzzifier) {
      if (o < outputs.size()) outputs[o] = value;
      reals[e.reals_last_value + o] = value;
      continue;
    }
    const bool integral = is_integral(out.defuzzifier.kind);
    double* y = reals + m.reals_aggregated + o * kMatlabPoints;
    double* location = reals + m.reals_locations + o * m.singleton_capacity;
    double* height = reals + m.reals_heights + o * m.singleton_capacity;
    std::size_t singletons = 0;
    // One column per rule (zeros where the rule did not fire or says nothing about this
    // output), or per consequent where a rule has several on this output.
    Fold point[kMatlabPoints];
    for (Fold& f : point) {
      f.connect_or = true;
      f.s = out.has_aggregation ? out.aggregation : SNorm::Maximum;
      f.start();
    }
    std::size_t columns = 0;
    double last_column[kMatlabPoints];
    const auto add_column = [&](const double* values) {
      ++columns;
      for (int i = 0; i < kMatlabPoints; ++i) {
        point[i].add(values ? values[i] : 0.0);
        last_column[i] = values ? values[i] : 0.0;
      }
    };
    double column[kMatlabPoints];
    for (std::size_t r = 0; r < e.rules.size(); ++r) {
      const RuleSpec& rule = e.rules[r];
      bool mentioned = false;
      for (std::uint32_t c = 0; c < rule.consequent_count; ++c) {
        const std::size_t ci = rule.consequent_begin + c;
        const ConsequentSpec& consequent = e.consequents[ci];
        if (static_cast<std::size_t>(consequent.output) != o) continue;
        mentioned = true;
        const bool fires = fired[r] != 0;
        if (integral) {
          if (fires) {
            const double* row = m.rows.data() + m.consequent_row[ci];
            const TNorm imp = e.blocks[rule.block].implication;
            for (int i = 0; i < kMatlabPoints; ++i) column[i] = implication(imp, degree[r], row[i]);
            add_column(column);
          } else {
            add_column(nullptr);
          }
        } else {
          double h = 0.0, z = 0.0;
          if (fires) {
            h = degree[r];
            for (std::uint32_t k = consequent.hedge_count; k-- > 0;)
              h = sugeno_hedge(e.hedges[consequent.hedge_begin + k], h);
            z = membership(out.terms[static_cast<std::size_t>(consequent.term)], 0.0, input_values);
          }
          location[singletons] = z;
          height[singletons++] = h;
        }
        if (fires) {
          reals[out.reals_activation_degree + static_cast<std::size_t>(count)] = degree[r];
          ints[out.ints_activation_term + static_cast<std::size_t>(count)] = consequent.term;
          ++count;
        }
      }
      if (!mentioned) {
        if (integral)
          add_column(nullptr);
        else {
          location[singletons] = 0.0;
          height[singletons++] = 0.0;
        }
      }
    }
    if (integral) {
      if (columns == 1) {
        // The toolkit's aggregation of a single column reduces over the points instead (a row
        // vector to max/sum/...): every point then carries that one value.
        Fold single;
        single.connect_or = true;
        single.s = point[0].s;
        single.start();
        for (int i = 0; i < kMatlabPoints; ++i) single.add(last_column[i]);
        std::fill(y, y + kMatlabPoints, single.result());
      } else {
        for (int i = 0; i < kMatlabPoints; ++i) y[i] = point[i].result();
      }
      value = defuzzify(out.defuzzifier.kind, m.x[o].data(), y, kMatlabPoints, scratch);
    } else {
      // Singletons sorted by location (stably; NaN last), equal locations merged, zero heights dropped.
      for (std::size_t i = 1; i < singletons; ++i)
        for (std::size_t j = i; j > 0; --j) {
          const double a = location[j - 1], b = location[j];
          const bool out_of_order = (std::isnan(a) && !std::isnan(b)) || b < a;
          if (!out_of_order) break;
          std::swap(location[j - 1], location[j]);
          std::swap(height[j - 1], height[j]);
        }
      const SNorm aggregation = out.has_aggregation ? out.aggregation : SNorm::Maximum;
      for (std::size_t i = 0; i + 1 < singletons; ++i)
        if (location[i] == location[i + 1]) {
          height[i + 1] = merge(aggregation, height[i], height[i + 1]);
          height[i] = 0.0;
        }
      double weighted = 0.0, weights = 0.0;
      for (std::size_t i = 0; i < singletons; ++i)
        if (height[i] != 0.0) {
          weighted += height[i] * location[i];
          weights += height[i];
        }
      value = out.defuzzifier.kind == DefuzzifierKind::WeightedSum ? weighted : weighted / weights;
    }
    if (out.lock_range) value = fl_bound(value, out.minimum, out.maximum);
    reals[e.reals_last_value + o] = value;
    if (o < outputs.size()) outputs[o] = value;
  }
}

}  // namespace fuzzynav::fuzzy::detail
