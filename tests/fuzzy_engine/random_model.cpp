// SPDX-License-Identifier: GPL-3.0-or-later
#include "random_model.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <variant>

#include "fuzzy_engine/function.hpp"

namespace fuzzynav::test {
namespace fz = fuzzynav::fuzzy;

namespace {

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
int integer(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
bool chance(Rng& rng, double p) { return std::bernoulli_distribution(p)(rng); }

double height(Rng& rng) { return chance(rng, 0.75) ? 1.0 : uniform(rng, 0.2, 1.0); }

// Three sorted points in [lo, hi]; sometimes two coincide (a degenerate shape).
std::vector<double> sorted_points(Rng& rng, int n, double lo, double hi) {
  std::vector<double> p(static_cast<std::size_t>(n));
  for (double& v : p) v = uniform(rng, lo, hi);
  std::sort(p.begin(), p.end());
  if (n > 1 && chance(rng, 0.08)) {
    const auto i = static_cast<std::size_t>(integer(rng, 0, n - 2));
    p[i + 1] = p[i];
  }
  return p;
}

std::vector<double> parameters_of(const fz::TermShape& shape) {
  return std::visit(
      [](const auto& t) -> std::vector<double> {
        using T = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<T, fz::Bell>)
          return {t.center, t.center - t.width, t.center + t.width};
        else if constexpr (std::is_same_v<T, fz::Binary>)
          return {t.start};
        else if constexpr (std::is_same_v<T, fz::Concave>)
          return {t.inflection, t.end, 2 * t.end - t.inflection};
        else if constexpr (std::is_same_v<T, fz::Constant>)
          return {t.value};
        else if constexpr (std::is_same_v<T, fz::Cosine>)
          return {t.center, t.center - t.width / 2, t.center + t.width / 2};
        else if constexpr (std::is_same_v<T, fz::Discrete>) {
          std::vector<double> v;
          for (const auto& p : t.points) v.push_back(p.first);
          return v;
        } else if constexpr (std::is_same_v<T, fz::Gaussian>)
          return {t.mean, t.mean - t.standard_deviation, t.mean + t.standard_deviation};
        else if constexpr (std::is_same_v<T, fz::GaussianProduct>)
          return {t.mean_a, t.mean_b};
        else if constexpr (std::is_same_v<T, fz::Linear>)
          return {};
        else if constexpr (std::is_same_v<T, fz::PiShape>)
          return {t.bottom_left,
                  t.top_left,
                  t.top_right,
                  t.bottom_right,
                  (t.bottom_left + t.top_left) / 2,
                  (t.top_right + t.bottom_right) / 2};
        else if constexpr (std::is_same_v<T, fz::Ramp> || std::is_same_v<T, fz::Rectangle> ||
                           std::is_same_v<T, fz::SShape> || std::is_same_v<T, fz::ZShape>)
          return {t.start, t.end, (t.start + t.end) / 2};
        else if constexpr (std::is_same_v<T, fz::Sigmoid>)
          return {t.inflection};
        else if constexpr (std::is_same_v<T, fz::SigmoidDifference> || std::is_same_v<T, fz::SigmoidProduct>)
          return {t.left, t.right};
        else if constexpr (std::is_same_v<T, fz::Spike>)
          return {t.center, t.center - t.width, t.center + t.width};
        else if constexpr (std::is_same_v<T, fz::Trapezoid>)
          return {t.vertex_a, t.vertex_b, t.vertex_c, t.vertex_d};
        else if constexpr (std::is_same_v<T, fz::Triangle>)
          return {t.vertex_a, t.vertex_b, t.vertex_c};
        else if constexpr (std::is_same_v<T, fz::Function>)
          return {};
      },
      shape);
}

// ---- random formulas ----------------------------------------------------------------------
// A tree printed with the fewest parentheses fuzzylite's precedence needs (and now and then
// more), and compiled to the postfix program the same tree means.
struct Formula {
  std::string text;
  int precedence = 1000;  // of the top operator (1000: an operand or a call)
  std::vector<fz::FunctionStep> program;
};

std::string number_text(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

Formula leaf(Rng& rng, std::size_t inputs, std::size_t outputs) {
  Formula f;
  const int draw = integer(rng, 0, 9);
  if (draw < 4) {
    f.text = "x";
    f.program.push_back({fz::FunctionOp::X, 0, 0.0});
  } else if (draw < 6 || (inputs == 0 && outputs == 0)) {
    const double v = chance(rng, 0.3) ? static_cast<double>(integer(rng, 0, 4)) : uniform(rng, 0.05, 9.95);
    f.text = number_text(v);
    f.program.push_back({fz::FunctionOp::Number, 0, std::stod(f.text)});
  } else if (draw < 9 || outputs == 0) {
    const auto i = static_cast<std::int32_t>(integer(rng, 0, static_cast<int>(inputs) - 1));
    f.text = "in" + std::to_string(i);
    f.program.push_back({fz::FunctionOp::Input, i, 0.0});
  } else {
    const auto o = static_cast<std::int32_t>(integer(rng, 0, static_cast<int>(outputs) - 1));
    f.text = "out" + std::to_string(o);
    f.program.push_back({fz::FunctionOp::Output, o, 0.0});
  }
  return f;
}

std::string wrapped(const Formula& f, bool parenthesize) {
  return parenthesize ? "(" + f.text + ")" : f.text;
}

Formula random_formula(Rng& rng, std::size_t inputs, std::size_t outputs, int depth) {
  if (depth == 0 || chance(rng, 0.25)) return leaf(rng, inputs, outputs);
  const auto steps = fz::function_steps();
  const fz::FunctionStepInfo& info =
      steps[static_cast<std::size_t>(integer(rng, 0, static_cast<int>(steps.size()) - 1))];
  Formula a = random_formula(rng, inputs, outputs, depth - 1);
  Formula out;
  const bool extra = chance(rng, 0.15);  // redundant parentheses
  if (info.kind == fz::FunctionStepKind::Function) {
    Formula b;
    out.text = std::string(info.name) + "(" + a.text;
    out.program = a.program;
    if (info.arity == 2) {
      b = random_formula(rng, inputs, outputs, depth - 1);
      out.text += ", " + b.text;
      out.program.insert(out.program.end(), b.program.begin(), b.program.end());
    }
    out.text += ")";
  } else if (info.arity == 1) {
    // A prefix operator binds tighter than everything: its operand needs parentheses unless
    // it is an operand, a call or another prefix operation.
    out.text = std::string(info.name) + wrapped(a, a.precedence < info.precedence || extra);
    out.program = a.program;
    out.precedence = info.precedence;
  } else {
    Formula b = random_formula(rng, inputs, outputs, depth - 1);
    const int p = info.precedence;
    // Left-associative: the left operand keeps equal precedence bare, the right one needs
    // parentheses; right-associative (^) the other way round.
    const bool left_parens = info.right_associative ? a.precedence <= p : a.precedence < p;
    const bool right_parens = info.right_associative ? b.precedence < p : b.precedence <= p;
    const bool word = info.name == "and" || info.name == "or";
    const std::string op =
        word || chance(rng, 0.5) ? " " + std::string(info.name) + " " : std::string(info.name);
    out.text =
        wrapped(a, left_parens || extra) + op + wrapped(b, right_parens || (extra && chance(rng, 0.5)));
    out.program = a.program;
    out.program.insert(out.program.end(), b.program.begin(), b.program.end());
    out.precedence = p;
  }
  out.program.push_back({info.op, 0, 0.0});
  return out;
}

}  // namespace

fz::TermShape random_shape(Rng& rng, double lo, double hi) {
  const double span = hi - lo;
  const auto width = [&] { return chance(rng, 0.03) ? 0.0 : uniform(rng, 0.05, 0.6) * span; };
  switch (integer(rng, 0, 17)) {
    case 0:
      return fz::Bell{uniform(rng, lo, hi), width(), uniform(rng, 0.5, 4.0), height(rng)};
    case 1:
      return fz::Binary{uniform(rng, lo, hi), chance(rng, 0.5) ? hi + span : lo - span, height(rng)};
    case 2: {
      const double inflection = uniform(rng, lo, hi), end = uniform(rng, lo, hi);
      return fz::Concave{inflection, end, height(rng)};
    }
    case 3:
      return fz::Cosine{uniform(rng, lo, hi), width(), height(rng)};
    case 4: {
      fz::Discrete d;
      const int n = integer(rng, 1, 6);
      auto xs = sorted_points(rng, n, lo, hi);
      xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
      for (double x : xs) d.points.emplace_back(x, chance(rng, 0.2) ? 1.0 : uniform(rng, 0.0, 1.0));
      d.height = height(rng);
      return d;
    }
    case 5:
      return fz::Gaussian{uniform(rng, lo, hi), width(), height(rng)};
    case 6: {
      auto m = sorted_points(rng, 2, lo, hi);
      if (chance(rng, 0.2)) std::swap(m[0], m[1]);
      return fz::GaussianProduct{m[0], width(), m[1], width(), height(rng)};
    }
    case 7: {
      const auto p = sorted_points(rng, 4, lo, hi);
      return fz::PiShape{p[0], p[1], p[2], p[3], height(rng)};
    }
    case 8: {
      auto p = sorted_points(rng, 2, lo, hi);
      if (chance(rng, 0.5)) std::swap(p[0], p[1]);
      return fz::Ramp{p[0], p[1], height(rng)};
    }
    case 9: {
      const auto p = sorted_points(rng, 2, lo, hi);
      return fz::Rectangle{p[0], p[1], height(rng)};
    }
    case 10: {
      const double slope = uniform(rng, 2.0, 40.0) / span * (chance(rng, 0.5) ? 1 : -1);
      return fz::Sigmoid{uniform(rng, lo, hi), slope, height(rng)};
    }
    case 11: {
      const auto p = sorted_points(rng, 2, lo, hi);
      return fz::SigmoidDifference{p[0], uniform(rng, 2.0, 40.0) / span, uniform(rng, 2.0, 40.0) / span, p[1],
                                   height(rng)};
    }
    case 12: {
      const auto p = sorted_points(rng, 2, lo, hi);
      return fz::SigmoidProduct{p[0], uniform(rng, 2.0, 40.0) / span, -uniform(rng, 2.0, 40.0) / span, p[1],
                                height(rng)};
    }
    case 13:
      return fz::Spike{uniform(rng, lo, hi), width(), height(rng)};
    case 14: {
      const auto p = sorted_points(rng, 2, lo, hi);
      return fz::SShape{p[0], p[1], height(rng)};
    }
    case 15: {
      auto p = sorted_points(rng, 4, lo, hi);
      if (chance(rng, 0.1)) p[0] = -std::numeric_limits<double>::infinity();
      if (chance(rng, 0.1)) p[3] = std::numeric_limits<double>::infinity();
      return fz::Trapezoid{p[0], p[1], p[2], p[3], height(rng)};
    }
    case 16: {
      auto p = sorted_points(rng, 3, lo, hi);
      if (chance(rng, 0.1)) p[0] = -std::numeric_limits<double>::infinity();
      if (chance(rng, 0.1)) p[2] = std::numeric_limits<double>::infinity();
      return fz::Triangle{p[0], p[1], p[2], height(rng)};
    }
    default: {
      const auto p = sorted_points(rng, 2, lo, hi);
      return fz::ZShape{p[0], p[1], height(rng)};
    }
  }
}

fz::TermShape random_output_shape(Rng& rng, OutputKind kind, double lo, double hi, std::size_t inputs) {
  switch (kind) {
    case OutputKind::Mamdani: {
      // Integral defuzzifiers sample the term over the output range: keep infinite vertices out.
      for (;;) {
        fz::TermShape shape = random_shape(rng, lo, hi);
        bool finite = true;
        for (double p : parameters_of(shape)) finite = finite && std::isfinite(p);
        if (finite) return shape;
      }
    }
    case OutputKind::TakagiSugeno: {
      // Now and then a membership-function term among the constants and linear terms: fuzzylite
      // takes its Tsukamoto value (Automatic) or its membership at the degree (TakagiSugeno).
      if (chance(rng, 0.1)) return random_output_shape(rng, OutputKind::Tsukamoto, lo, hi, inputs);
      if (chance(rng, 0.5)) return fz::Constant{uniform(rng, lo, hi)};
      fz::Linear linear;
      const std::size_t n = inputs + (chance(rng, 0.6) ? 1 : 0);
      for (std::size_t i = 0; i < n; ++i) linear.coefficients.push_back(uniform(rng, -2.0, 2.0));
      return linear;
    }
    case OutputKind::Tsukamoto: {
      auto p = sorted_points(rng, 2, lo, hi);
      if (chance(rng, 0.5)) std::swap(p[0], p[1]);
      switch (integer(rng, 0, 4)) {
        case 0:
          return fz::Ramp{p[0], p[1], height(rng)};
        case 1:
          return fz::Sigmoid{uniform(rng, lo, hi),
                             uniform(rng, 2.0, 40.0) / (hi - lo) * (p[0] < p[1] ? 1 : -1), height(rng)};
        case 2:
          return fz::SShape{std::min(p[0], p[1]), std::max(p[0], p[1]), height(rng)};
        case 3:
          return fz::ZShape{std::min(p[0], p[1]), std::max(p[0], p[1]), height(rng)};
        default:
          return fz::Concave{p[0], p[1], height(rng)};
      }
    }
  }
  return fz::Constant{0.0};
}

std::vector<double> characteristic_points(Rng& rng, const fz::TermShape& shape, double lo, double hi) {
  std::vector<double> points;
  for (double p : parameters_of(shape)) {
    if (!std::isfinite(p)) continue;
    for (double d : {0.0, 1e-7, -1e-7, 5e-7, -5e-7, 2e-6, -2e-6, 1e-3, -1e-3}) points.push_back(p + d);
  }
  const double span = hi - lo;
  for (int i = 0; i < 60; ++i) points.push_back(uniform(rng, lo - 0.2 * span, hi + 0.2 * span));
  points.push_back(lo);
  points.push_back(hi);
  points.push_back(std::numeric_limits<double>::quiet_NaN());
  points.push_back(std::numeric_limits<double>::infinity());
  points.push_back(-std::numeric_limits<double>::infinity());
  return points;
}

}  // namespace fuzzynav::test

namespace fuzzynav::test {
namespace {

template <typename Enum>
Enum pick(Rng& rng, std::initializer_list<Enum> values) {
  const auto i = static_cast<std::size_t>(integer(rng, 0, static_cast<int>(values.size()) - 1));
  return *(values.begin() + static_cast<std::ptrdiff_t>(i));
}

fz::TNorm random_tnorm(Rng& rng) {
  return pick(rng, {fz::TNorm::Minimum, fz::TNorm::AlgebraicProduct, fz::TNorm::BoundedDifference,
                    fz::TNorm::DrasticProduct, fz::TNorm::EinsteinProduct, fz::TNorm::HamacherProduct,
                    fz::TNorm::NilpotentMinimum});
}

fz::SNorm random_snorm(Rng& rng) {
  return pick(rng, {fz::SNorm::Maximum, fz::SNorm::AlgebraicSum, fz::SNorm::BoundedSum, fz::SNorm::DrasticSum,
                    fz::SNorm::EinsteinSum, fz::SNorm::HamacherSum, fz::SNorm::NilpotentMaximum,
                    fz::SNorm::NormalizedSum, fz::SNorm::UnboundedSum});
}

fz::Hedge random_hedge(Rng& rng) {
  return pick(
      rng, {fz::Hedge::Not, fz::Hedge::Very, fz::Hedge::Somewhat, fz::Hedge::Extremely, fz::Hedge::Seldom});
}

std::vector<fz::Hedge> random_hedges(Rng& rng, double p_first, double p_more) {
  std::vector<fz::Hedge> hedges;
  if (chance(rng, p_first)) {
    hedges.push_back(random_hedge(rng));
    while (hedges.size() < 3 && chance(rng, p_more)) hedges.push_back(random_hedge(rng));
  }
  return hedges;
}

// A random antecedent over `leaves` propositions, as a postfix program (random tree shape).
void random_antecedent(Rng& rng, fz::Rule& rule, int leaves, std::int32_t& next_proposition) {
  if (leaves == 1) {
    rule.antecedent.push_back({fz::AntecedentNode::Kind::Proposition, next_proposition++});
    return;
  }
  const int left = integer(rng, 1, leaves - 1);
  random_antecedent(rng, rule, left, next_proposition);
  random_antecedent(rng, rule, leaves - left, next_proposition);
  rule.antecedent.push_back(
      {chance(rng, 0.6) ? fz::AntecedentNode::Kind::And : fz::AntecedentNode::Kind::Or, 0});
}

fz::Activation random_activation(Rng& rng) {
  fz::Activation a;
  a.kind = pick(rng, {fz::ActivationKind::General, fz::ActivationKind::General, fz::ActivationKind::First,
                      fz::ActivationKind::Last, fz::ActivationKind::Highest, fz::ActivationKind::Lowest,
                      fz::ActivationKind::Proportional, fz::ActivationKind::Threshold});
  a.number_of_rules = integer(rng, 1, 3);
  if (a.kind == fz::ActivationKind::First || a.kind == fz::ActivationKind::Last)
    a.threshold = chance(rng, 0.5) ? 0.0 : uniform(rng, 0.0, 0.6);
  if (a.kind == fz::ActivationKind::Threshold) {
    a.comparison = pick(
        rng, {fz::Comparison::LessThan, fz::Comparison::LessThanOrEqualTo, fz::Comparison::EqualTo,
              fz::Comparison::NotEqualTo, fz::Comparison::GreaterThanOrEqualTo, fz::Comparison::GreaterThan});
    a.threshold = chance(rng, 0.2) ? 1.0 : uniform(rng, 0.0, 1.0);
  }
  return a;
}

}  // namespace

fz::Function random_function(Rng& rng, std::size_t inputs, std::size_t outputs, bool bounded) {
  Formula f = random_formula(rng, inputs, outputs, integer(rng, 1, 4));
  if (bounded) {
    // min(1, max(0, f)): a membership degree (NaN-ignoring: a NaN f gives 0).
    Formula clamped;
    clamped.text = "min(1, max(0, " + f.text + "))";
    clamped.program = {{fz::FunctionOp::Number, 0, 1.0}, {fz::FunctionOp::Number, 0, 0.0}};
    clamped.program.insert(clamped.program.end(), f.program.begin(), f.program.end());
    clamped.program.push_back({fz::FunctionOp::Max, 0, 0.0});
    clamped.program.push_back({fz::FunctionOp::Min, 0, 0.0});
    f = std::move(clamped);
  }
  return fz::Function{f.text, f.program};
}

fz::EngineModel random_engine(Rng& rng, const RandomEngineOptions& options) {
  fz::EngineModel model;
  model.name = "random";
  const int inputs = integer(rng, 1, 4);
  // Drawn before the inputs only when their Function terms may read outputs (so that the
  // classic engines' random stream stays as it was).
  int outputs = options.functions ? integer(rng, 1, 3) : 0;
  for (int i = 0; i < inputs; ++i) {
    fz::InputVariable in;
    in.name = "in" + std::to_string(i);
    in.minimum = uniform(rng, -5.0, 5.0);
    in.maximum = in.minimum + uniform(rng, 0.5, 10.0);
    in.lock_range = chance(rng, 0.3);
    in.enabled = chance(rng, 0.95);
    const int terms = integer(rng, 1, 5);
    for (int t = 0; t < terms; ++t)
      in.terms.push_back(fz::Term{"t" + std::to_string(t), random_shape(rng, in.minimum, in.maximum)});
    model.inputs.push_back(std::move(in));
  }
  // Function terms on inputs read the inputs and the outputs' previous values.
  if (options.functions)
    for (auto& in : model.inputs)
      for (auto& term : in.terms)
        if (chance(rng, 0.25))
          term.shape = random_function(rng, model.inputs.size(), static_cast<std::size_t>(outputs), true);
  if (!options.functions) outputs = integer(rng, 1, 3);
  for (int o = 0; o < outputs; ++o) {
    fz::OutputVariable out;
    out.name = "out" + std::to_string(o);
    out.minimum = uniform(rng, -5.0, 5.0);
    out.maximum = out.minimum + uniform(rng, 0.5, 10.0);
    out.lock_range = chance(rng, 0.3);
    out.enabled = chance(rng, 0.95);
    out.lock_previous = chance(rng, 0.3);
    out.default_value = chance(rng, 0.3) ? std::numeric_limits<double>::quiet_NaN()
                                         : uniform(rng, out.minimum - 1.0, out.maximum + 1.0);
    const double kind_draw = uniform(rng, 0.0, 1.0);
    const OutputKind kind = kind_draw < 0.7   ? OutputKind::Mamdani
                            : kind_draw < 0.9 ? OutputKind::TakagiSugeno
                                              : OutputKind::Tsukamoto;
    fz::Defuzzifier d;
    if (kind == OutputKind::Mamdani) {
      d.kind = pick(rng, {fz::DefuzzifierKind::Centroid, fz::DefuzzifierKind::Centroid,
                          fz::DefuzzifierKind::Bisector, fz::DefuzzifierKind::LargestOfMaximum,
                          fz::DefuzzifierKind::MeanOfMaximum, fz::DefuzzifierKind::SmallestOfMaximum});
      d.resolution = chance(rng, 0.5) ? 100 : integer(rng, 1, 300);
      out.aggregation = random_snorm(rng);
    } else {
      d.kind = chance(rng, 0.6) ? fz::DefuzzifierKind::WeightedAverage : fz::DefuzzifierKind::WeightedSum;
      d.weighted_type = chance(rng, 0.5)                   ? fz::WeightedType::Automatic
                        : kind == OutputKind::TakagiSugeno ? fz::WeightedType::TakagiSugeno
                                                           : fz::WeightedType::Tsukamoto;
      if (chance(rng, 0.5)) out.aggregation = random_snorm(rng);
    }
    out.defuzzifier = d;
    const int terms = integer(rng, 1, 5);
    for (int t = 0; t < terms; ++t)
      out.terms.push_back(fz::Term{
          "t" + std::to_string(t),
          random_output_shape(rng, kind, out.minimum, out.maximum, static_cast<std::size_t>(inputs))});
    // A formula in an output: sampled by integral defuzzifiers (bounded: a membership
    // function), taken at the activation degree by the weighted ones (any value).
    if (options.functions)
      for (auto& term : out.terms)
        if (chance(rng, 0.25))
          term.shape = random_function(rng, static_cast<std::size_t>(inputs),
                                       static_cast<std::size_t>(outputs), kind == OutputKind::Mamdani);
    model.outputs.push_back(std::move(out));
  }
  const int blocks = chance(rng, 0.8) ? 1 : 2;
  for (int b = 0; b < blocks; ++b) {
    fz::RuleBlock block;
    block.name = "block" + std::to_string(b);
    block.enabled = blocks == 1 || chance(rng, 0.9);
    block.conjunction = random_tnorm(rng);
    block.disjunction = random_snorm(rng);
    block.implication = random_tnorm(rng);
    block.activation = random_activation(rng);
    const int rules = integer(rng, 1, 10);
    for (int r = 0; r < rules; ++r) {
      fz::Rule rule;
      const int leaves = chance(rng, 0.3) ? 1 : integer(rng, 2, 4);
      for (int p = 0; p < leaves; ++p) {
        fz::Proposition proposition;
        // Chained inference: the degree the rules so far gave a term of an output.
        const bool output = options.chained && chance(rng, 0.3);
        proposition.kind = output ? fz::VariableKind::Output : fz::VariableKind::Input;
        proposition.variable = integer(rng, 0, (output ? outputs : inputs) - 1);
        const std::size_t term_count =
            output ? model.outputs[static_cast<std::size_t>(proposition.variable)].terms.size()
                   : model.inputs[static_cast<std::size_t>(proposition.variable)].terms.size();
        proposition.hedges = random_hedges(rng, 0.3, 0.3);
        if (chance(rng, 0.05)) {
          proposition.hedges.push_back(fz::Hedge::Any);
          proposition.term = fz::kNoTerm;
        } else {
          proposition.term = integer(rng, 0, static_cast<int>(term_count) - 1);
        }
        rule.propositions.push_back(std::move(proposition));
      }
      std::int32_t next_proposition = 0;
      random_antecedent(rng, rule, leaves, next_proposition);
      const int consequents = chance(rng, 0.6) ? 1 : 2;
      for (int c = 0; c < consequents; ++c) {
        fz::Proposition proposition;
        proposition.variable = integer(rng, 0, outputs - 1);
        const auto& out = model.outputs[static_cast<std::size_t>(proposition.variable)];
        proposition.term = integer(rng, 0, static_cast<int>(out.terms.size()) - 1);
        proposition.hedges = random_hedges(rng, 0.2, 0.2);
        rule.consequents.push_back(std::move(proposition));
      }
      const double w = uniform(rng, 0.0, 1.0);
      rule.weight = w < 0.6 ? 1.0 : w < 0.9 ? uniform(rng, 0.0, 1.0) : uniform(rng, 1.0, 2.0);
      rule.enabled = chance(rng, 0.95);
      block.rules.push_back(std::move(rule));
    }
    model.rule_blocks.push_back(std::move(block));
  }
  return model;
}

std::vector<double> random_inputs(Rng& rng, const fz::EngineModel& model) {
  std::vector<double> values;
  for (const auto& in : model.inputs) {
    const double span = in.maximum - in.minimum;
    const double draw = uniform(rng, 0.0, 1.0);
    if (draw < 0.8)
      values.push_back(uniform(rng, in.minimum, in.maximum));
    else if (draw < 0.96)
      values.push_back(uniform(rng, in.minimum - 0.5 * span, in.maximum + 0.5 * span));
    else if (draw < 0.98)
      values.push_back(std::numeric_limits<double>::quiet_NaN());
    else
      values.push_back(chance(rng, 0.5) ? std::numeric_limits<double>::infinity()
                                        : -std::numeric_limits<double>::infinity());
  }
  return values;
}

}  // namespace fuzzynav::test
