// SPDX-License-Identifier: GPL-3.0-or-later
#include "fuzzy_engine/fuzzylite_bridge.hpp"

#include <fl/Headers.h>

#include <cmath>
#include <iostream>
#include <mutex>
#include <sstream>
#include <type_traits>
#include <variant>

#include "fuzzy_engine/function.hpp"
#include "fuzzy_engine/names.hpp"

namespace fuzzynav::fuzzy {

void FuzzyliteEngineDeleter::operator()(fl::Engine* engine) const noexcept { delete engine; }

namespace {

[[noreturn]] void fail(const std::string& message) { throw FuzzyliteError(message); }

// ---- model -> fuzzylite ------------------------------------------------------------------

fl::Term* new_fl_term(const Term& term, const fl::Engine* engine) {
  const std::string& n = term.name;
  return std::visit(
      [&](const auto& t) -> fl::Term* {
        using T = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<T, Bell>)
          return new fl::Bell(n, t.center, t.width, t.slope, t.height);
        else if constexpr (std::is_same_v<T, Binary>)
          return new fl::Binary(n, t.start, t.direction, t.height);
        else if constexpr (std::is_same_v<T, Concave>)
          return new fl::Concave(n, t.inflection, t.end, t.height);
        else if constexpr (std::is_same_v<T, Constant>)
          return new fl::Constant(n, t.value);
        else if constexpr (std::is_same_v<T, Cosine>)
          return new fl::Cosine(n, t.center, t.width, t.height);
        else if constexpr (std::is_same_v<T, Discrete>) {
          std::vector<fl::Discrete::Pair> xy(t.points.begin(), t.points.end());
          return new fl::Discrete(n, xy, t.height);
        } else if constexpr (std::is_same_v<T, Gaussian>)
          return new fl::Gaussian(n, t.mean, t.standard_deviation, t.height);
        else if constexpr (std::is_same_v<T, GaussianProduct>)
          return new fl::GaussianProduct(n, t.mean_a, t.standard_deviation_a, t.mean_b,
                                         t.standard_deviation_b, t.height);
        else if constexpr (std::is_same_v<T, Linear>)
          return new fl::Linear(n, t.coefficients, engine);
        else if constexpr (std::is_same_v<T, PiShape>)
          return new fl::PiShape(n, t.bottom_left, t.top_left, t.top_right, t.bottom_right, t.height);
        else if constexpr (std::is_same_v<T, Ramp>)
          return new fl::Ramp(n, t.start, t.end, t.height);
        else if constexpr (std::is_same_v<T, Rectangle>)
          return new fl::Rectangle(n, t.start, t.end, t.height);
        else if constexpr (std::is_same_v<T, Sigmoid>)
          return new fl::Sigmoid(n, t.inflection, t.slope, t.height);
        else if constexpr (std::is_same_v<T, SigmoidDifference>)
          return new fl::SigmoidDifference(n, t.left, t.rising, t.falling, t.right, t.height);
        else if constexpr (std::is_same_v<T, SigmoidProduct>)
          return new fl::SigmoidProduct(n, t.left, t.rising, t.falling, t.right, t.height);
        else if constexpr (std::is_same_v<T, Spike>)
          return new fl::Spike(n, t.center, t.width, t.height);
        else if constexpr (std::is_same_v<T, SShape>)
          return new fl::SShape(n, t.start, t.end, t.height);
        else if constexpr (std::is_same_v<T, Trapezoid>)
          return new fl::Trapezoid(n, t.vertex_a, t.vertex_b, t.vertex_c, t.vertex_d, t.height);
        else if constexpr (std::is_same_v<T, Triangle>)
          return new fl::Triangle(n, t.vertex_a, t.vertex_b, t.vertex_c, t.height);
        else if constexpr (std::is_same_v<T, ZShape>)
          return new fl::ZShape(n, t.start, t.end, t.height);
        else if constexpr (std::is_same_v<T, Function>)
          return new fl::Function(n, t.formula, engine);  // loaded once every variable exists
      },
      term.shape);
}

fl::TNorm* new_fl_tnorm(std::optional<TNorm> norm) {
  if (!norm) return nullptr;
  return fl::FactoryManager::instance()->tnorm()->constructObject(std::string(name_of(*norm)));
}

fl::SNorm* new_fl_snorm(std::optional<SNorm> norm) {
  if (!norm) return nullptr;
  return fl::FactoryManager::instance()->snorm()->constructObject(std::string(name_of(*norm)));
}

fl::Activation* new_fl_activation(const std::optional<Activation>& activation) {
  if (!activation) return nullptr;
  const Activation& a = *activation;
  switch (a.kind) {
    case ActivationKind::General:
      return new fl::General();
    case ActivationKind::First:
      return new fl::First(a.number_of_rules, a.threshold);
    case ActivationKind::Last:
      return new fl::Last(a.number_of_rules, a.threshold);
    case ActivationKind::Highest:
      return new fl::Highest(a.number_of_rules);
    case ActivationKind::Lowest:
      return new fl::Lowest(a.number_of_rules);
    case ActivationKind::Proportional:
      return new fl::Proportional();
    case ActivationKind::Threshold:
      return new fl::Threshold(std::string(name_of(a.comparison)), a.threshold);
  }
  return nullptr;
}

fl::WeightedDefuzzifier::Type fl_weighted_type(WeightedType type) {
  switch (type) {
    case WeightedType::Automatic:
      return fl::WeightedDefuzzifier::Automatic;
    case WeightedType::TakagiSugeno:
      return fl::WeightedDefuzzifier::TakagiSugeno;
    case WeightedType::Tsukamoto:
      return fl::WeightedDefuzzifier::Tsukamoto;
  }
  return fl::WeightedDefuzzifier::Automatic;
}

fl::Defuzzifier* new_fl_defuzzifier(const std::optional<Defuzzifier>& defuzzifier) {
  if (!defuzzifier) return nullptr;
  const Defuzzifier& d = *defuzzifier;
  switch (d.kind) {
    case DefuzzifierKind::Centroid:
      return new fl::Centroid(d.resolution);
    case DefuzzifierKind::Bisector:
      return new fl::Bisector(d.resolution);
    case DefuzzifierKind::LargestOfMaximum:
      return new fl::LargestOfMaximum(d.resolution);
    case DefuzzifierKind::MeanOfMaximum:
      return new fl::MeanOfMaximum(d.resolution);
    case DefuzzifierKind::SmallestOfMaximum:
      return new fl::SmallestOfMaximum(d.resolution);
    case DefuzzifierKind::WeightedAverage:
      return new fl::WeightedAverage(fl_weighted_type(d.weighted_type));
    case DefuzzifierKind::WeightedSum:
      return new fl::WeightedSum(fl_weighted_type(d.weighted_type));
  }
  return nullptr;
}

void append_proposition(std::string& out, const std::string& variable, const std::vector<Hedge>& hedges,
                        const std::string* term) {
  out += variable;
  out += " is";
  for (const Hedge h : hedges) {
    out += ' ';
    out += name_of(h);
  }
  const bool ends_with_any = !hedges.empty() && hedges.back() == Hedge::Any;
  if (term) {
    out += ' ';
    out += *term;
  } else if (!ends_with_any) {
    out += " any";
  }
}

template <typename Variable>
const Variable& checked(const std::vector<Variable>& variables, std::int32_t index, const char* what) {
  if (index < 0 || static_cast<std::size_t>(index) >= variables.size())
    fail(std::string("rule refers to ") + what + " variable #" + std::to_string(index) +
         ", which does not exist");
  return variables[static_cast<std::size_t>(index)];
}

template <typename Variable>
const std::string* checked_term(const Variable& variable, std::int32_t term) {
  if (term == kNoTerm) return nullptr;
  if (term < 0 || static_cast<std::size_t>(term) >= variable.terms.size())
    fail("rule refers to term #" + std::to_string(term) + " of variable '" + variable.name +
         "', which does not exist");
  return &variable.terms[static_cast<std::size_t>(term)].name;
}

// ---- fuzzylite -> model ------------------------------------------------------------------

// fuzzylite's parse tree of a formula -> a postfix program. A binary node evaluates
// `binary(right, left)`: its right child is the first operand (Function::Node::evaluate).
void program_from_fl(const fl::Function::Node* node, const fl::Engine* engine, const std::string& where,
                     std::vector<FunctionStep>& program, int depth) {
  if (!node) fail(where + ": malformed formula tree");
  if (depth > 256) fail(where + ": formula nested too deeply");
  if (node->element) {
    const auto op = find_function_step(node->element->name);
    if (!op || info_of(*op).arity != node->element->arity)
      fail(where + ": unsupported formula element " + node->element->name);
    if (node->element->arity == 2) {
      program_from_fl(node->right.get(), engine, where, program, depth + 1);
      program_from_fl(node->left.get(), engine, where, program, depth + 1);
    } else {
      program_from_fl(node->left.get(), engine, where, program, depth + 1);
    }
    program.push_back({*op, 0, 0.0});
    return;
  }
  if (!node->variable.empty()) {
    if (node->variable == "x") {
      program.push_back({FunctionOp::X, 0, 0.0});
      return;
    }
    if (engine) {
      for (std::size_t i = 0; i < engine->numberOfInputVariables(); ++i)
        if (engine->getInputVariable(i)->getName() == node->variable) {
          program.push_back({FunctionOp::Input, static_cast<std::int32_t>(i), 0.0});
          return;
        }
      for (std::size_t i = 0; i < engine->numberOfOutputVariables(); ++i)
        if (engine->getOutputVariable(i)->getName() == node->variable) {
          program.push_back({FunctionOp::Output, static_cast<std::int32_t>(i), 0.0});
          return;
        }
    }
    fail(where + ": the formula refers to unknown variable " + node->variable);
  }
  program.push_back({FunctionOp::Number, 0, node->value});
}

TermShape shape_from_fl(const fl::Term& term, const fl::Engine* engine) {
  if (auto* t = dynamic_cast<const fl::Function*>(&term)) {
    Function function;
    function.formula = t->getFormula();
    const std::string where = "term '" + term.getName() + "' (Function " + function.formula + ")";
    if (!t->root()) fail(where + ": fuzzylite did not load the formula");
    program_from_fl(t->root(), engine, where, function.program, 0);
    return function;
  }
  const double h = term.getHeight();
  if (auto* t = dynamic_cast<const fl::Bell*>(&term))
    return Bell{t->getCenter(), t->getWidth(), t->getSlope(), h};
  if (auto* t = dynamic_cast<const fl::Binary*>(&term)) return Binary{t->getStart(), t->getDirection(), h};
  if (auto* t = dynamic_cast<const fl::Concave*>(&term)) return Concave{t->getInflection(), t->getEnd(), h};
  if (auto* t = dynamic_cast<const fl::Constant*>(&term)) return Constant{t->getValue()};
  if (auto* t = dynamic_cast<const fl::Cosine*>(&term)) return Cosine{t->getCenter(), t->getWidth(), h};
  if (auto* t = dynamic_cast<const fl::Discrete*>(&term)) {
    Discrete d;
    d.points.assign(t->xy().begin(), t->xy().end());
    d.height = h;
    return d;
  }
  if (auto* t = dynamic_cast<const fl::Gaussian*>(&term))
    return Gaussian{t->getMean(), t->getStandardDeviation(), h};
  if (auto* t = dynamic_cast<const fl::GaussianProduct*>(&term))
    return GaussianProduct{t->getMeanA(), t->getStandardDeviationA(), t->getMeanB(),
                           t->getStandardDeviationB(), h};
  if (auto* t = dynamic_cast<const fl::Linear*>(&term)) return Linear{t->coefficients()};
  if (auto* t = dynamic_cast<const fl::PiShape*>(&term))
    return PiShape{t->getBottomLeft(), t->getTopLeft(), t->getTopRight(), t->getBottomRight(), h};
  if (auto* t = dynamic_cast<const fl::Ramp*>(&term)) return Ramp{t->getStart(), t->getEnd(), h};
  if (auto* t = dynamic_cast<const fl::Rectangle*>(&term)) return Rectangle{t->getStart(), t->getEnd(), h};
  if (auto* t = dynamic_cast<const fl::Sigmoid*>(&term)) return Sigmoid{t->getInflection(), t->getSlope(), h};
  if (auto* t = dynamic_cast<const fl::SigmoidDifference*>(&term))
    return SigmoidDifference{t->getLeft(), t->getRising(), t->getFalling(), t->getRight(), h};
  if (auto* t = dynamic_cast<const fl::SigmoidProduct*>(&term))
    return SigmoidProduct{t->getLeft(), t->getRising(), t->getFalling(), t->getRight(), h};
  if (auto* t = dynamic_cast<const fl::Spike*>(&term)) return Spike{t->getCenter(), t->getWidth(), h};
  if (auto* t = dynamic_cast<const fl::SShape*>(&term)) return SShape{t->getStart(), t->getEnd(), h};
  if (auto* t = dynamic_cast<const fl::Trapezoid*>(&term))
    return Trapezoid{t->getVertexA(), t->getVertexB(), t->getVertexC(), t->getVertexD(), h};
  if (auto* t = dynamic_cast<const fl::Triangle*>(&term))
    return Triangle{t->getVertexA(), t->getVertexB(), t->getVertexC(), h};
  if (auto* t = dynamic_cast<const fl::ZShape*>(&term)) return ZShape{t->getStart(), t->getEnd(), h};
  fail("term '" + term.getName() + "' has type " + term.className() + ", which fuzzynav does not support");
}

std::vector<Term> terms_from_fl(const fl::Variable& variable, const fl::Engine* engine) {
  std::vector<Term> terms;
  for (const fl::Term* term : variable.terms())
    terms.push_back(Term{term->getName(), shape_from_fl(*term, engine)});
  return terms;
}

template <typename Enum>
std::optional<Enum> norm_from_fl(const fl::Norm* norm, NameTable<Enum> table, const std::string& where) {
  if (!norm) return std::nullopt;
  if (auto value = find_name(table, norm->className())) return value;
  fail(where + ": unsupported norm " + norm->className());
}

std::optional<Activation> activation_from_fl(const fl::Activation* activation, const std::string& where) {
  if (!activation) return std::nullopt;
  Activation a;
  if (dynamic_cast<const fl::General*>(activation)) {
    a.kind = ActivationKind::General;
  } else if (auto* first = dynamic_cast<const fl::First*>(activation)) {
    a.kind = ActivationKind::First;
    a.number_of_rules = first->getNumberOfRules();
    a.threshold = first->getThreshold();
  } else if (auto* last = dynamic_cast<const fl::Last*>(activation)) {
    a.kind = ActivationKind::Last;
    a.number_of_rules = last->getNumberOfRules();
    a.threshold = last->getThreshold();
  } else if (auto* highest = dynamic_cast<const fl::Highest*>(activation)) {
    a.kind = ActivationKind::Highest;
    a.number_of_rules = highest->getNumberOfRules();
  } else if (auto* lowest = dynamic_cast<const fl::Lowest*>(activation)) {
    a.kind = ActivationKind::Lowest;
    a.number_of_rules = lowest->getNumberOfRules();
  } else if (dynamic_cast<const fl::Proportional*>(activation)) {
    a.kind = ActivationKind::Proportional;
  } else if (auto* threshold = dynamic_cast<const fl::Threshold*>(activation)) {
    a.kind = ActivationKind::Threshold;
    a.threshold = threshold->getValue();
    const auto comparison = find_name(comparison_names(), threshold->comparisonOperator());
    if (!comparison) fail(where + ": unsupported threshold comparison " + threshold->comparisonOperator());
    a.comparison = *comparison;
  } else {
    fail(where + ": unsupported activation method " + activation->className());
  }
  return a;
}

std::optional<Defuzzifier> defuzzifier_from_fl(const fl::Defuzzifier* defuzzifier, const std::string& where) {
  if (!defuzzifier) return std::nullopt;
  Defuzzifier d;
  const auto kind = find_name(defuzzifier_names(), defuzzifier->className());
  if (!kind) fail(where + ": unsupported defuzzifier " + defuzzifier->className());
  d.kind = *kind;
  if (auto* integral = dynamic_cast<const fl::IntegralDefuzzifier*>(defuzzifier)) {
    d.resolution = integral->getResolution();
  } else if (auto* weighted = dynamic_cast<const fl::WeightedDefuzzifier*>(defuzzifier)) {
    switch (weighted->getType()) {
      case fl::WeightedDefuzzifier::Automatic:
        d.weighted_type = WeightedType::Automatic;
        break;
      case fl::WeightedDefuzzifier::TakagiSugeno:
        d.weighted_type = WeightedType::TakagiSugeno;
        break;
      case fl::WeightedDefuzzifier::Tsukamoto:
        d.weighted_type = WeightedType::Tsukamoto;
        break;
    }
  }
  return d;
}

template <typename Pointer>
std::int32_t index_of(const std::vector<Pointer>& items, const void* item) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (static_cast<const void*>(items[i]) == item) return static_cast<std::int32_t>(i);
  return -1;
}

// `variables` are where the proposition's variable may be; an antecedent also looks in
// `outputs` (chained inference).
Proposition proposition_from_fl(const fl::Proposition& p, const std::vector<const fl::Variable*>& variables,
                                const std::string& rule_text,
                                const std::vector<const fl::Variable*>* outputs = nullptr) {
  Proposition proposition;
  proposition.variable = index_of(variables, p.variable);
  if (proposition.variable < 0 && outputs) {
    proposition.variable = index_of(*outputs, p.variable);
    proposition.kind = VariableKind::Output;
  }
  if (proposition.variable < 0)
    fail("rule '" + rule_text + "': variable '" + (p.variable ? p.variable->getName() : "?") +
         "' cannot appear there (a consequent concludes an output variable)");
  for (const fl::Hedge* h : p.hedges) {
    const auto hedge = find_name(hedge_names(), h->name());
    if (!hedge) fail("rule '" + rule_text + "': unsupported hedge " + h->name());
    proposition.hedges.push_back(*hedge);
  }
  if (p.term) {
    proposition.term = index_of(p.variable->terms(), p.term);
    if (proposition.term < 0) fail("rule '" + rule_text + "': term '" + p.term->getName() + "' not found");
  } else {
    proposition.term = kNoTerm;
  }
  return proposition;
}

void antecedent_from_fl(const fl::Expression* node, const std::vector<const fl::Variable*>& inputs,
                        const std::vector<const fl::Variable*>& outputs, Rule& rule) {
  if (!node) fail("rule '" + rule.text + "' has an empty antecedent");
  if (node->type() == fl::Expression::Proposition) {
    rule.propositions.push_back(
        proposition_from_fl(*static_cast<const fl::Proposition*>(node), inputs, rule.text, &outputs));
    rule.antecedent.push_back(
        {AntecedentNode::Kind::Proposition, static_cast<std::int32_t>(rule.propositions.size() - 1)});
    return;
  }
  const auto* op = static_cast<const fl::Operator*>(node);
  antecedent_from_fl(op->left, inputs, outputs, rule);
  antecedent_from_fl(op->right, inputs, outputs, rule);
  if (op->name == fl::Rule::andKeyword())
    rule.antecedent.push_back({AntecedentNode::Kind::And, 0});
  else if (op->name == fl::Rule::orKeyword())
    rule.antecedent.push_back({AntecedentNode::Kind::Or, 0});
  else
    fail("rule '" + rule.text + "': unknown operator " + op->name);
}

// FllImporter reports rules it could not load only on std::cout; capture those messages.
class CoutCapture {
 public:
  CoutCapture() : previous_(std::cout.rdbuf(buffer_.rdbuf())) {}
  ~CoutCapture() { std::cout.rdbuf(previous_); }
  CoutCapture(const CoutCapture&) = delete;
  CoutCapture& operator=(const CoutCapture&) = delete;
  std::string text() const { return buffer_.str(); }

 private:
  std::ostringstream buffer_;
  std::streambuf* previous_;
};

std::mutex& cout_capture_mutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

std::string fuzzylite_rule_text(const EngineModel& model, const Rule& rule) {
  std::vector<std::string> stack;
  for (const AntecedentNode& node : rule.antecedent) {
    if (node.kind == AntecedentNode::Kind::Proposition) {
      if (node.proposition < 0 || static_cast<std::size_t>(node.proposition) >= rule.propositions.size())
        fail("rule '" + rule.text + "': antecedent refers to a missing proposition");
      const Proposition& p = rule.propositions[static_cast<std::size_t>(node.proposition)];
      std::string text;
      if (p.kind == VariableKind::Output) {
        const OutputVariable& variable = checked(model.outputs, p.variable, "output");
        append_proposition(text, variable.name, p.hedges, checked_term(variable, p.term));
      } else {
        const InputVariable& variable = checked(model.inputs, p.variable, "input");
        append_proposition(text, variable.name, p.hedges, checked_term(variable, p.term));
      }
      stack.push_back(std::move(text));
    } else {
      if (stack.size() < 2) fail("rule '" + rule.text + "': malformed antecedent program");
      std::string right = std::move(stack.back());
      stack.pop_back();
      std::string left = std::move(stack.back());
      stack.pop_back();
      stack.push_back("(" + left + (node.kind == AntecedentNode::Kind::And ? " and " : " or ") + right + ")");
    }
  }
  if (stack.size() != 1) fail("rule '" + rule.text + "': malformed antecedent program");
  std::string text = "if " + stack.front() + " then ";
  for (std::size_t i = 0; i < rule.consequents.size(); ++i) {
    const Proposition& p = rule.consequents[i];
    const OutputVariable& variable = checked(model.outputs, p.variable, "output");
    if (i > 0) text += " and ";
    append_proposition(text, variable.name, p.hedges, checked_term(variable, p.term));
  }
  return text;
}

FuzzyliteEngine fuzzylite_from_model(const EngineModel& model) {
  FuzzyliteEngine engine(new fl::Engine(model.name));
  engine->setDescription(model.description);
  for (const InputVariable& in : model.inputs) {
    auto* variable = new fl::InputVariable(in.name, in.minimum, in.maximum);
    engine->addInputVariable(variable);
    variable->setDescription(in.description);
    variable->setEnabled(in.enabled);
    variable->setLockValueInRange(in.lock_range);
    for (const Term& term : in.terms) variable->addTerm(new_fl_term(term, engine.get()));
  }
  for (const OutputVariable& out : model.outputs) {
    auto* variable = new fl::OutputVariable(out.name, out.minimum, out.maximum);
    engine->addOutputVariable(variable);
    variable->setDescription(out.description);
    variable->setEnabled(out.enabled);
    variable->setLockValueInRange(out.lock_range);
    variable->setAggregation(new_fl_snorm(out.aggregation));
    variable->setDefuzzifier(new_fl_defuzzifier(out.defuzzifier));
    variable->setDefaultValue(out.default_value);
    variable->setLockPreviousValue(out.lock_previous);
    for (const Term& term : out.terms) variable->addTerm(new_fl_term(term, engine.get()));
  }
  // A Function term evaluates itself once when loaded, which needs every variable it names.
  for (const fl::Variable* variable : engine->variables())
    for (fl::Term* term : variable->terms())
      if (auto* function = dynamic_cast<fl::Function*>(term)) {
        try {
          function->load();
        } catch (const std::exception& e) {
          fail("fuzzylite rejected the formula of term '" + function->getName() + "' (" +
               function->getFormula() + "): " + e.what());
        }
      }
  for (const RuleBlock& block : model.rule_blocks) {
    auto* rule_block = new fl::RuleBlock(block.name);
    engine->addRuleBlock(rule_block);
    rule_block->setDescription(block.description);
    rule_block->setEnabled(block.enabled);
    rule_block->setConjunction(new_fl_tnorm(block.conjunction));
    rule_block->setDisjunction(new_fl_snorm(block.disjunction));
    rule_block->setImplication(new_fl_tnorm(block.implication));
    rule_block->setActivation(new_fl_activation(block.activation));
    for (const Rule& rule : block.rules) {
      const std::string text = fuzzylite_rule_text(model, rule);
      fl::Rule* fl_rule = nullptr;
      try {
        fl_rule = fl::Rule::parse(text, engine.get());
      } catch (const std::exception& e) {
        fail("fuzzylite rejected rule '" + text + "': " + e.what());
      }
      fl_rule->setWeight(rule.weight);
      fl_rule->setEnabled(rule.enabled);
      rule_block->addRule(fl_rule);
    }
  }
  return engine;
}

FuzzyliteEngine fuzzylite_from_fll(std::string_view fll_text, std::string_view source_name) {
  const std::string source(source_name);
  FuzzyliteEngine engine;
  std::string log;
  {
    const std::lock_guard<std::mutex> lock(cout_capture_mutex());
    CoutCapture capture;
    try {
      engine.reset(fl::FllImporter().fromString(std::string(fll_text)));
    } catch (const std::exception& e) {
      log = capture.text();
      fail(source + ": fuzzylite could not import the rulebase: " + e.what());
    }
    log = capture.text();
  }
  std::string problems;
  for (const fl::InputVariable* variable : engine->inputVariables())
    if (std::isinf(variable->getMinimum()) || std::isinf(variable->getMaximum()))
      problems += "\n  input variable '" + variable->getName() + "' has no finite range (missing `range:`?)";
  for (const fl::OutputVariable* variable : engine->outputVariables())
    if (std::isinf(variable->getMinimum()) || std::isinf(variable->getMaximum()))
      problems += "\n  output variable '" + variable->getName() + "' has no finite range (missing `range:`?)";
  for (const fl::RuleBlock* block : engine->ruleBlocks())
    for (const fl::Rule* rule : block->rules())
      if (!rule->isLoaded()) problems += "\n  rule did not load: " + rule->getText();
  if (!problems.empty()) {
    std::string message = source + ": fuzzylite imported the rulebase with defects:" + problems;
    if (!log.empty()) message += "\nfuzzylite said:\n" + log;
    fail(message);
  }
  return engine;
}

EngineModel model_from_fuzzylite(const fl::Engine& engine) {
  EngineModel model;
  model.name = engine.getName();
  model.description = engine.getDescription();
  std::vector<const fl::Variable*> inputs, outputs;
  for (const fl::InputVariable* in : engine.inputVariables()) {
    inputs.push_back(in);
    InputVariable variable;
    variable.name = in->getName();
    variable.description = in->getDescription();
    variable.enabled = in->isEnabled();
    variable.minimum = in->getMinimum();
    variable.maximum = in->getMaximum();
    variable.lock_range = in->isLockValueInRange();
    variable.terms = terms_from_fl(*in, &engine);
    model.inputs.push_back(std::move(variable));
  }
  for (const fl::OutputVariable* out : engine.outputVariables()) {
    outputs.push_back(out);
    const std::string where = "output variable '" + out->getName() + "'";
    OutputVariable variable;
    variable.name = out->getName();
    variable.description = out->getDescription();
    variable.enabled = out->isEnabled();
    variable.minimum = out->getMinimum();
    variable.maximum = out->getMaximum();
    variable.lock_range = out->isLockValueInRange();
    variable.terms = terms_from_fl(*out, &engine);
    variable.aggregation = norm_from_fl(out->getAggregation(), snorm_names(), where);
    variable.defuzzifier = defuzzifier_from_fl(out->getDefuzzifier(), where);
    variable.default_value = out->getDefaultValue();
    variable.lock_previous = out->isLockPreviousValue();
    model.outputs.push_back(std::move(variable));
  }
  for (const fl::RuleBlock* rb : engine.ruleBlocks()) {
    const std::string where = "rule block '" + rb->getName() + "'";
    RuleBlock block;
    block.name = rb->getName();
    block.description = rb->getDescription();
    block.enabled = rb->isEnabled();
    block.conjunction = norm_from_fl(rb->getConjunction(), tnorm_names(), where);
    block.disjunction = norm_from_fl(rb->getDisjunction(), snorm_names(), where);
    block.implication = norm_from_fl(rb->getImplication(), tnorm_names(), where);
    block.activation = activation_from_fl(rb->getActivation(), where);
    for (const fl::Rule* r : rb->rules()) {
      if (!r->isLoaded()) fail(where + ": rule is not loaded: " + r->getText());
      Rule rule;
      rule.text = r->getText();
      rule.weight = r->getWeight();
      rule.enabled = r->isEnabled();
      antecedent_from_fl(r->getAntecedent()->getExpression(), inputs, outputs, rule);
      for (const fl::Proposition* p : r->getConsequent()->conclusions())
        rule.consequents.push_back(proposition_from_fl(*p, outputs, rule.text));
      block.rules.push_back(std::move(rule));
    }
    model.rule_blocks.push_back(std::move(block));
  }
  return model;
}

}  // namespace fuzzynav::fuzzy
