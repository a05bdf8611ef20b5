// SPDX-License-Identifier: GPL-3.0-or-later
// The rulebase model: what a rulebase file says, with every name resolved to an index.
//
// This is the contract between dsl/ (which parses FLL, JSON and .fis text into an EngineModel
// and writes one back) and fuzzy_engine/ (which compiles an EngineModel into an immutable,
// fast `Engine`). It is plain data: no pointers, no virtual calls, no Boost or JSON types.
// Vocabulary and defaults follow fuzzylite 6 (term, hedge, T-norm, S-norm, activation,
// defuzzifier), so an FLL file maps onto it one to one.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace fuzzynav::fuzzy {

// ---------------------------------------------------------------------------------------------
// Terms: one small value struct per fuzzylite 6 term type.
// Parameter names and order are fuzzylite's; `height` scales the membership (FLL's optional
// trailing parameter, default 1).

struct Bell {
  double center, width, slope, height = 1.0;
};
struct Binary {
  double start, direction, height = 1.0;
};
struct Concave {
  double inflection, end, height = 1.0;
};
struct Constant {
  double value;
};
struct Cosine {
  double center, width, height = 1.0;
};
struct Discrete {
  std::vector<std::pair<double, double>> points;
  double height = 1.0;
};
struct Gaussian {
  double mean, standard_deviation, height = 1.0;
};
struct GaussianProduct {
  double mean_a, standard_deviation_a, mean_b, standard_deviation_b, height = 1.0;
};
// Linear (Takagi-Sugeno): coefficients[i] * input_i summed over the engine's input variables,
// plus an optional constant as the last coefficient (size == inputs or inputs + 1).
struct Linear {
  std::vector<double> coefficients;
};
struct PiShape {
  double bottom_left, top_left, top_right, bottom_right, height = 1.0;
};
struct Ramp {
  double start, end, height = 1.0;
};
struct Rectangle {
  double start, end, height = 1.0;
};
struct Sigmoid {
  double inflection, slope, height = 1.0;
};
struct SigmoidDifference {
  double left, rising, falling, right, height = 1.0;
};
struct SigmoidProduct {
  double left, rising, falling, right, height = 1.0;
};
struct Spike {
  double center, width, height = 1.0;
};
struct SShape {
  double start, end, height = 1.0;
};
struct Trapezoid {
  double vertex_a, vertex_b, vertex_c, vertex_d, height = 1.0;
};
struct Triangle {
  double vertex_a, vertex_b, vertex_c, height = 1.0;
};
struct ZShape {
  double start, end, height = 1.0;
};

// Function: fuzzylite's formula term (`term: f Function x^2 + 2 * other`). The formula is an
// expression over `x` (the point at which the membership is taken), the engine's input and
// output variables by name, numbers, fuzzylite's operators and functions. `program` is the
// formula compiled (by dsl/, or from fuzzylite's parse tree) into postfix steps with every name
// resolved to an index, so that it is evaluated without allocating and can be printed back as
// an expression in another language (fuzzy_engine/function.hpp: evaluation, names, C). An input
// variable reads its value (after lock-range); an output variable its last value, as fuzzylite's
// OutputVariable::getValue() at that moment (docs/engine.md). No height (as in fuzzylite).
enum class FunctionOp : std::uint8_t {
  // operands (push one value)
  Number,  // `value`
  X,       // the membership's argument
  Input,   // input variable `index`
  Output,  // output variable `index`
  // unary operators: `~` (negation) and `!` (logical not: 0 if the operand is 1, else 1)
  Negate,
  Not,
  // binary operators, by fuzzylite's precedence: ^ (right-associative); * / %; + -; and; or
  Power,
  Multiply,
  Divide,
  Modulo,
  Add,
  Subtract,
  And,
  Or,
  // functions of one argument
  Acos,
  Asin,
  Atan,
  Ceil,
  Cos,
  Cosh,
  Exp,
  Abs,
  Fabs,
  Floor,
  Log,
  Log10,
  Round,
  Sin,
  Sinh,
  Sqrt,
  Tan,
  Tanh,
  Log1p,
  Acosh,
  Asinh,
  Atanh,
  // functions of two arguments
  Gt,
  Ge,
  Eq,
  Neq,
  Le,
  Lt,
  Min,
  Max,
  Pow,
  Atan2,
  Fmod,
};

struct FunctionStep {
  FunctionOp op = FunctionOp::Number;
  std::int32_t index = 0;  // Input, Output: the variable's index
  double value = 0.0;      // Number
};

struct Function {
  std::string formula;                // as written (the writers keep it)
  std::vector<FunctionStep> program;  // postfix: operands before their operator
};

using TermShape = std::variant<Bell, Binary, Concave, Constant, Cosine, Discrete, Gaussian, GaussianProduct,
                               Linear, PiShape, Ramp, Rectangle, Sigmoid, SigmoidDifference, SigmoidProduct,
                               Spike, SShape, Trapezoid, Triangle, ZShape, Function>;

struct Term {
  std::string name;
  TermShape shape;
};

// ---------------------------------------------------------------------------------------------
// Operators. An absent operator (FLL `none`, or the setting left out) is std::nullopt.

enum class TNorm {
  Minimum,
  AlgebraicProduct,
  BoundedDifference,
  DrasticProduct,
  EinsteinProduct,
  HamacherProduct,
  NilpotentMinimum
};

enum class SNorm {
  Maximum,
  AlgebraicSum,
  BoundedSum,
  DrasticSum,
  EinsteinSum,
  HamacherSum,
  NilpotentMaximum,
  NormalizedSum,
  UnboundedSum
};

// Hedges, applied to a membership degree. In a proposition `x is h1 h2 TERM` the hedge next to
// the term applies first (h2, then h1), as in fuzzylite.
enum class Hedge { Not, Very, Somewhat, Extremely, Seldom, Any };

enum class ActivationKind { General, First, Last, Highest, Lowest, Proportional, Threshold };
enum class Comparison { LessThan, LessThanOrEqualTo, EqualTo, NotEqualTo, GreaterThanOrEqualTo, GreaterThan };

struct Activation {
  ActivationKind kind = ActivationKind::General;
  int number_of_rules = 1;  // First, Last, Highest, Lowest
  double threshold = 0.0;   // First, Last (minimum degree), Threshold (comparison value)
  Comparison comparison = Comparison::GreaterThanOrEqualTo;  // Threshold
};

enum class DefuzzifierKind {
  Centroid,
  Bisector,
  LargestOfMaximum,
  MeanOfMaximum,
  SmallestOfMaximum,
  WeightedAverage,
  WeightedSum
};
// For WeightedAverage/WeightedSum, as in fuzzylite 6 (`WeightedAverage TakagiSugeno`).
enum class WeightedType { Automatic, TakagiSugeno, Tsukamoto };

struct Defuzzifier {
  DefuzzifierKind kind = DefuzzifierKind::Centroid;
  int resolution = 100;  // integral defuzzifiers: fuzzylite's default is 100
  WeightedType weighted_type = WeightedType::Automatic;
};

// ---------------------------------------------------------------------------------------------
// Variables

struct InputVariable {
  std::string name;
  std::string description;
  bool enabled = true;
  double minimum = -std::numeric_limits<double>::infinity();
  double maximum = std::numeric_limits<double>::infinity();
  bool lock_range = false;  // clamp the input value into [minimum, maximum]
  std::vector<Term> terms;
};

struct OutputVariable {
  std::string name;
  std::string description;
  bool enabled = true;
  double minimum = -std::numeric_limits<double>::infinity();
  double maximum = std::numeric_limits<double>::infinity();
  bool lock_range = false;  // clamp the defuzzified value into [minimum, maximum]
  std::vector<Term> terms;
  std::optional<SNorm> aggregation;
  std::optional<Defuzzifier> defuzzifier;
  double default_value = std::numeric_limits<double>::quiet_NaN();  // when no rule fires
  bool lock_previous = false;  // keep the previous value instead of the default
};

// ---------------------------------------------------------------------------------------------
// Rules. The antecedent is stored in postfix order (operands before their operator), so it is
// evaluated with a small stack; parentheses and precedence (`and` binds tighter than `or`, both
// left-associative, as in fuzzylite) are resolved by the parser.

inline constexpr std::int32_t kNoTerm = -1;  // `x is any`: a proposition with no term

// Which variables a proposition's index refers to. Consequents conclude outputs; antecedents
// test inputs and, in fuzzylite's chained inference, outputs too: `if power is HIGH then ...`
// reads the degree to which the rules evaluated so far have activated HIGH of `power`
// (docs/engine.md, "Chained inference").
enum class VariableKind : std::uint8_t { Input, Output };

struct Proposition {
  std::int32_t variable = 0;  // index into EngineModel::inputs or ::outputs (see `kind`)
  std::int32_t term = 0;      // index into that variable's terms, or kNoTerm
  std::vector<Hedge> hedges;  // as written, left to right
  // Antecedents: Input (the default) or Output. Consequents are always over outputs and keep
  // the default (it is not read there).
  VariableKind kind = VariableKind::Input;
};

struct AntecedentNode {
  enum class Kind : std::uint8_t { Proposition, And, Or };
  Kind kind = Kind::Proposition;
  std::int32_t proposition = 0;  // index into Rule::propositions when kind == Proposition
};

struct Rule {
  std::string text;                        // the rule as written (for traces and messages)
  std::vector<Proposition> propositions;   // antecedent propositions (inputs, or outputs: `kind`)
  std::vector<AntecedentNode> antecedent;  // postfix program over `propositions`
  std::vector<Proposition> consequents;    // over output variables; joined by `and`
  double weight = 1.0;
  bool enabled = true;
};

struct RuleBlock {
  std::string name;
  std::string description;
  bool enabled = true;
  std::optional<TNorm> conjunction;
  std::optional<SNorm> disjunction;
  std::optional<TNorm> implication;
  std::optional<Activation> activation;  // fuzzylite's default when absent: General
  std::vector<Rule> rules;
};

// How the engine evaluates: fuzzylite 6 semantics (FLL and JSON), or MATLAB/Octave `evalfis`
// semantics (a model read from a .fis file: 101 output samples, trapezoidal centroid, ...).
enum class Semantics { Fuzzylite, Matlab };

struct EngineModel {
  std::string name;
  std::string description;
  std::vector<InputVariable> inputs;
  std::vector<OutputVariable> outputs;
  std::vector<RuleBlock> rule_blocks;
  Semantics semantics = Semantics::Fuzzylite;
  // Free-form JSON object text (the JSON rulebase's `properties`, e.g. a mirror map for the
  // symmetry check). Kept verbatim so that conversions lose nothing; empty when absent.
  std::string properties_json;
};

}  // namespace fuzzynav::fuzzy
