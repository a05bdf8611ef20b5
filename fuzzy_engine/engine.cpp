// SPDX-License-Identifier: GPL-3.0-or-later
// Compiling an EngineModel into the flat arrays of detail::CompiledEngine.
#include "fuzzy_engine/engine.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "fuzzy_engine/detail/compiled_engine.hpp"
#include "fuzzy_engine/function.hpp"
#include "fuzzy_engine/membership.hpp"
#include "fuzzy_engine/names.hpp"
#include "fuzzy_engine/operators.hpp"

namespace fuzzynav::fuzzy {
namespace {

using detail::kNone;

// Resolutions above this are almost surely a typo; they would also cost
// terms x resolution doubles of memory.
constexpr int kMaxResolution = 1'000'000;

[[noreturn]] void fail(const std::string& message) { throw CompileError(message); }

bool is_integral(DefuzzifierKind kind) {
  return kind == DefuzzifierKind::Centroid || kind == DefuzzifierKind::Bisector ||
         kind == DefuzzifierKind::LargestOfMaximum || kind == DefuzzifierKind::MeanOfMaximum ||
         kind == DefuzzifierKind::SmallestOfMaximum;
}

std::string rule_name(const RuleBlock& block, std::size_t index, const Rule& rule) {
  std::string name = "rule " + std::to_string(index + 1);
  if (!block.name.empty()) name += " of rule block '" + block.name + "'";
  if (!rule.text.empty()) name += " ('" + rule.text + "')";
  return name;
}

void check_terms(const std::vector<Term>& terms, const std::string& variable, const EngineModel& model) {
  for (const Term& term : terms) {
    if (const auto* function = std::get_if<Function>(&term.shape)) {
      const std::string problem = check_function(*function, model.inputs.size(), model.outputs.size());
      if (!problem.empty()) fail("term '" + term.name + "' of variable '" + variable + "': " + problem);
    }
    if (const auto* discrete = std::get_if<Discrete>(&term.shape)) {
      if (discrete->points.empty())
        fail("term '" + term.name + "' of variable '" + variable +
             "': a Discrete term needs at least one point");
      for (std::size_t i = 1; i < discrete->points.size(); ++i)
        if (!(discrete->points[i - 1].first <= discrete->points[i].first))
          fail("term '" + term.name + "' of variable '" + variable +
               "': the points of a Discrete term must be sorted by x");
    }
  }
}

class Compiler {
 public:
  explicit Compiler(const EngineModel& model) : model_(model) {}

  std::shared_ptr<detail::CompiledEngine> run() {
    auto compiled = std::make_shared<detail::CompiledEngine>();
    e_ = compiled.get();
    e_->model = model_;
    compile_inputs();
    compile_rules();
    order_slots();
    finish_values();
    compile_outputs();
    plan_direct();
    layout();
    e_->semantics = model_.semantics;
    if (model_.semantics == Semantics::Matlab) detail::compile_matlab(*e_, e_->matlab);
    return compiled;
  }

 private:
  struct OutputUse {
    std::size_t consequents = 0;  // from enabled blocks, to this (enabled) output
    std::vector<std::optional<TNorm>> implications;
    std::vector<std::string> blocks;
    std::string first_user;
  };

  void compile_inputs() {
    for (const InputVariable& in : model_.inputs) {
      check_terms(in.terms, in.name, model_);
      e_->inputs.push_back({in.minimum, in.maximum, in.lock_range});
    }
  }

  std::int32_t slot_for(std::int32_t input, std::int32_t term) {
    const auto key = std::make_pair(input, term);
    if (auto it = slots_.find(key); it != slots_.end()) return it->second;
    const auto slot = static_cast<std::int32_t>(e_->slot_count++);
    slots_.emplace(key, slot);
    const TermShape& shape =
        model_.inputs[static_cast<std::size_t>(input)].terms[static_cast<std::size_t>(term)].shape;
    if (const auto* g = std::get_if<Gaussian>(&shape)) {
      e_->gaussian_slots.push_back(
          {input, slot, g->mean, 2.0 * g->standard_deviation * g->standard_deviation, g->height});
    } else if (detail::ShapeSlot s = shape_slot(input, slot, shape); s.kind != detail::SlotKind::Generic) {
      e_->shape_slots.push_back(s);
    } else {
      e_->generic_slots.push_back({input, slot, shape});
    }
    return slot;
  }

  static detail::ShapeSlot shape_slot(std::int32_t input, std::int32_t slot, const TermShape& shape) {
    using K = detail::SlotKind;
    detail::ShapeSlot s;
    s.input = input;
    s.slot = slot;
    const auto set = [&s](K kind, std::initializer_list<double> p) {
      s.kind = kind;
      std::size_t i = 0;
      for (double v : p) s.p[i++] = v;
    };
    std::visit(
        [&](const auto& t) {
          using T = std::decay_t<decltype(t)>;
          if constexpr (std::is_same_v<T, Bell>)
            set(K::Bell, {t.center, t.width, t.slope, t.height});
          else if constexpr (std::is_same_v<T, Binary>)
            set(K::Binary, {t.start, t.direction, t.height});
          else if constexpr (std::is_same_v<T, Concave>)
            set(K::Concave, {t.inflection, t.end, t.height});
          else if constexpr (std::is_same_v<T, Constant>)
            set(K::Constant, {t.value});
          else if constexpr (std::is_same_v<T, Cosine>)
            set(K::Cosine, {t.center, t.width, t.height});
          else if constexpr (std::is_same_v<T, GaussianProduct>)
            set(K::GaussianProduct,
                {t.mean_a, t.standard_deviation_a, t.mean_b, t.standard_deviation_b, t.height});
          else if constexpr (std::is_same_v<T, PiShape>)
            set(K::PiShape, {t.bottom_left, t.top_left, t.top_right, t.bottom_right, t.height});
          else if constexpr (std::is_same_v<T, Ramp>)
            set(K::Ramp, {t.start, t.end, t.height});
          else if constexpr (std::is_same_v<T, Rectangle>)
            set(K::Rectangle, {t.start, t.end, t.height});
          else if constexpr (std::is_same_v<T, Sigmoid>)
            set(K::Sigmoid, {t.inflection, t.slope, t.height});
          else if constexpr (std::is_same_v<T, SigmoidDifference>)
            set(K::SigmoidDifference, {t.left, t.rising, t.falling, t.right, t.height});
          else if constexpr (std::is_same_v<T, SigmoidProduct>)
            set(K::SigmoidProduct, {t.left, t.rising, t.falling, t.right, t.height});
          else if constexpr (std::is_same_v<T, Spike>)
            set(K::Spike, {t.center, t.width, t.height});
          else if constexpr (std::is_same_v<T, SShape>)
            set(K::SShape, {t.start, t.end, t.height});
          else if constexpr (std::is_same_v<T, Trapezoid>)
            set(K::Trapezoid, {t.vertex_a, t.vertex_b, t.vertex_c, t.vertex_d, t.height});
          else if constexpr (std::is_same_v<T, Triangle>)
            set(K::Triangle, {t.vertex_a, t.vertex_b, t.vertex_c, t.height});
          else if constexpr (std::is_same_v<T, ZShape>)
            set(K::ZShape, {t.start, t.end, t.height});
          else
            s.kind = K::Generic;  // Discrete, Linear, Function (and Gaussian, which has its own loop)
        },
        shape);
    return s;
  }

  std::uint32_t add_hedges(const std::vector<Hedge>& hedges) {
    const auto begin = static_cast<std::uint32_t>(e_->hedges.size());
    e_->hedges.insert(e_->hedges.end(), hedges.begin(), hedges.end());
    return begin;
  }

  // The value index a proposition over an output variable reads (chained inference).
  std::int32_t compile_output_proposition(const Proposition& p, const std::string& where) {
    if (p.variable < 0 || static_cast<std::size_t>(p.variable) >= model_.outputs.size())
      fail(where + ": the antecedent refers to output variable #" + std::to_string(p.variable) +
           ", but the engine has " + std::to_string(model_.outputs.size()) + " output variables");
    const OutputVariable& variable = model_.outputs[static_cast<std::size_t>(p.variable)];
    const bool any = p.term == kNoTerm || (!p.hedges.empty() && p.hedges.back() == Hedge::Any);
    if (!any && (p.term < 0 || static_cast<std::size_t>(p.term) >= variable.terms.size()))
      fail(where + ": the antecedent refers to term #" + std::to_string(p.term) + " of output variable '" +
           variable.name + "', which has " + std::to_string(variable.terms.size()) + " terms");
    if (!variable.enabled) return constant_value(0.0);
    if (any) return any_value(p.hedges);
    detail::OutputValue value;
    value.output = p.variable;
    value.term = p.term;
    value.hedge_begin = add_hedges(p.hedges);
    value.hedge_count = static_cast<std::uint32_t>(p.hedges.size());
    output_values_.push_back(value);
    rule_output_values_.push_back(static_cast<std::uint32_t>(output_values_.size() - 1));
    return kOutputBase + static_cast<std::int32_t>(output_values_.size() - 1);
  }

  // `x is [hedges] any`: fuzzylite never evaluates the term, the hedges apply to 1.
  std::int32_t any_value(const std::vector<Hedge>& hedges) {
    double value = 1.0;
    const std::size_t n = hedges.size() - (!hedges.empty() && hedges.back() == Hedge::Any ? 1 : 0);
    for (std::size_t i = n; i-- > 0;) value = hedge(hedges[i], value);
    return constant_value(value);
  }

  // The value index a proposition reads (see detail::HedgedValue).
  std::int32_t compile_proposition(const Proposition& p, const std::string& where) {
    if (p.kind == VariableKind::Output) return compile_output_proposition(p, where);
    if (p.variable < 0 || static_cast<std::size_t>(p.variable) >= model_.inputs.size())
      fail(where + ": the antecedent refers to input variable #" + std::to_string(p.variable) +
           ", but the engine has " + std::to_string(model_.inputs.size()) + " input variables");
    const InputVariable& variable = model_.inputs[static_cast<std::size_t>(p.variable)];
    const bool any = p.term == kNoTerm || (!p.hedges.empty() && p.hedges.back() == Hedge::Any);
    if (!any && (p.term < 0 || static_cast<std::size_t>(p.term) >= variable.terms.size()))
      fail(where + ": the antecedent refers to term #" + std::to_string(p.term) + " of input variable '" +
           variable.name + "', which has " + std::to_string(variable.terms.size()) + " terms");
    if (!variable.enabled)
      return constant_value(0.0);  // fuzzylite: 0 over a disabled variable, hedges or not
    if (any) return any_value(p.hedges);
    const std::int32_t slot = slot_for(p.variable, p.term);
    if (p.hedges.empty()) return slot;
    const auto key = std::make_pair(slot, p.hedges);
    if (auto it = hedged_.find(key); it != hedged_.end()) return it->second;
    detail::HedgedValue value;
    value.slot = slot;
    value.hedge_begin = add_hedges(p.hedges);
    value.hedge_count = static_cast<std::uint32_t>(p.hedges.size());
    hedged_values_.push_back(value);
    const auto index = static_cast<std::int32_t>(-1 - static_cast<std::int32_t>(hedged_values_.size() - 1));
    hedged_.emplace(key, index);
    return index;
  }

  // Constants, hedged values and output values get their final indices once the slots are
  // known: until then they are numbered from kConstantBase, negatively and from kOutputBase.
  static constexpr std::int32_t kConstantBase = 1 << 30;
  static constexpr std::int32_t kOutputBase = 1 << 29;
  std::int32_t constant_value(double value) {
    constants_.push_back(value);
    return kConstantBase + static_cast<std::int32_t>(constants_.size() - 1);
  }

  std::int32_t final_index(std::int32_t provisional) const {
    const auto slots = static_cast<std::int32_t>(e_->slot_count);
    const auto hedged = static_cast<std::int32_t>(hedged_values_.size());
    const auto constants = static_cast<std::int32_t>(constants_.size());
    if (provisional >= kConstantBase) return slots + hedged + (provisional - kConstantBase);
    if (provisional >= kOutputBase) return slots + hedged + constants + (provisional - kOutputBase);
    if (provisional < 0) return slots + (-1 - provisional);
    return provisional;
  }

  // The slots by kind (then by input and term, in the order they were met), in runs of one
  // kind: fuzzification dispatches once per run. The order of the slots does not matter to
  // the results (each writes its own value).
  void order_slots() {
    std::stable_sort(e_->shape_slots.begin(), e_->shape_slots.end(),
                     [](const detail::ShapeSlot& a, const detail::ShapeSlot& b) { return a.kind < b.kind; });
    for (std::size_t k = 0; k < e_->shape_slots.size(); ++k) {
      const detail::SlotKind kind = e_->shape_slots[k].kind;
      if (e_->slot_runs.empty() || e_->slot_runs.back().kind != kind)
        e_->slot_runs.push_back({kind, static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k)});
      e_->slot_runs.back().end = static_cast<std::uint32_t>(k + 1);
    }
  }

  // A fold when the program is one value, a left-deep chain of one operator, or any tree of
  // Minimum-`and`s or Maximum-`or`s (exactly associative and commutative, NaN-ignoring).
  void choose_shape(detail::RuleSpec& rule, const detail::BlockSpec& block) {
    const detail::Instruction* program = e_->program.data() + rule.program_begin;
    const std::uint32_t n = rule.program_size;
    detail::OpCode op = detail::OpCode::And;
    bool one_op = true, left_deep = program[0].op == detail::OpCode::Value;
    std::size_t ops = 0;
    for (std::uint32_t k = 0; k < n; ++k) {
      if (program[k].op == detail::OpCode::Value) {
        if (k > 0 && k % 2 == 0) left_deep = false;
        continue;
      }
      if (ops++ == 0) op = program[k].op;
      one_op = one_op && program[k].op == op;
      if (k % 2 != 0 || k < 2) left_deep = false;
    }
    const bool exact_any_order = (op == detail::OpCode::And && block.conjunction == TNorm::Minimum) ||
                                 (op == detail::OpCode::Or && block.disjunction == SNorm::Maximum);
    if (ops > 0 && !(one_op && (left_deep || exact_any_order))) return;
    rule.shape = detail::AntecedentShape::Fold;
    rule.fold_op = op;
    rule.fold_begin = static_cast<std::uint32_t>(e_->fold_values.size());
    for (std::uint32_t k = 0; k < n; ++k)
      if (program[k].op == detail::OpCode::Value)
        e_->fold_values.push_back(static_cast<std::uint32_t>(program[k].value));
    rule.fold_size = static_cast<std::uint32_t>(e_->fold_values.size() - rule.fold_begin);
  }

  // Values are numbered [slots | hedged | constants] once every proposition was seen.
  void finish_values() {
    for (detail::Instruction& instruction : e_->program)
      if (instruction.op == detail::OpCode::Value) instruction.value = final_index(instruction.value);
    e_->hedged_values = hedged_values_;
    e_->constants = constants_;
    e_->static_value_count = e_->slot_count + hedged_values_.size() + constants_.size();
    e_->output_values = output_values_;
    for (std::size_t k = 0; k < output_values_.size(); ++k)
      e_->output_values[k].value = static_cast<std::uint32_t>(e_->static_value_count + k);
    e_->value_count = e_->static_value_count + output_values_.size();
    e_->rule_output_values = rule_output_values_;
    for (std::size_t b = 0; b < e_->blocks.size(); ++b) {
      detail::BlockSpec& block = e_->blocks[b];
      block.min_folds_only = true;
      for (std::uint32_t r = block.rule_begin; r < block.rule_begin + block.rule_count; ++r) {
        detail::RuleSpec& rule = e_->rules[r];
        choose_shape(rule, block);
        block.min_folds_only = block.min_folds_only && rule.shape == detail::AntecedentShape::Fold &&
                               (rule.fold_size == 1 ||
                                (rule.fold_op == detail::OpCode::And && block.conjunction == TNorm::Minimum));
        block.chained = block.chained || rule.output_value_count > 0;
      }
      block.min_folds_only = block.min_folds_only && !block.chained;
    }
  }

  void compile_rules() {
    for (std::size_t b = 0; b < model_.rule_blocks.size(); ++b) {
      const RuleBlock& block = model_.rule_blocks[b];
      detail::BlockSpec spec;
      spec.enabled = block.enabled;
      spec.activation = block.activation.value_or(Activation{});
      if (block.conjunction) spec.conjunction = *block.conjunction;
      if (block.disjunction) spec.disjunction = *block.disjunction;
      if (block.implication) spec.implication = *block.implication;
      spec.rule_begin = static_cast<std::uint32_t>(e_->rules.size());
      spec.rule_count = static_cast<std::uint32_t>(block.rules.size());
      const std::string block_name =
          block.name.empty() ? "rule block " + std::to_string(b + 1) : "rule block '" + block.name + "'";
      if (spec.activation.kind == ActivationKind::First || spec.activation.kind == ActivationKind::Last ||
          spec.activation.kind == ActivationKind::Highest || spec.activation.kind == ActivationKind::Lowest) {
        if (spec.activation.number_of_rules < 0)
          fail(block_name + ": the activation's number of rules must not be negative");
      }
      for (std::size_t r = 0; r < block.rules.size(); ++r) {
        const Rule& rule = block.rules[r];
        const std::string where = rule_name(block, r, rule);
        detail::RuleSpec rs;
        rs.block = static_cast<std::uint32_t>(b);
        rs.index_in_block = static_cast<std::uint32_t>(r);
        rs.enabled = rule.enabled;
        rs.weight = rule.weight;
        if (!std::isfinite(rule.weight)) fail(where + ": the weight must be a finite number");
        rs.program_begin = static_cast<std::uint32_t>(e_->program.size());
        rs.output_value_begin = static_cast<std::uint32_t>(rule_output_values_.size());
        std::size_t depth = 0;
        bool uses_and = false, uses_or = false;
        for (const AntecedentNode& node : rule.antecedent) {
          detail::Instruction instruction;
          if (node.kind == AntecedentNode::Kind::Proposition) {
            if (node.proposition < 0 ||
                static_cast<std::size_t>(node.proposition) >= rule.propositions.size())
              fail(where + ": the antecedent program refers to proposition #" +
                   std::to_string(node.proposition) + ", but the rule has " +
                   std::to_string(rule.propositions.size()));
            instruction.op = detail::OpCode::Value;
            instruction.value =
                compile_proposition(rule.propositions[static_cast<std::size_t>(node.proposition)], where);
            ++depth;
            e_->max_stack = std::max(e_->max_stack, depth);
          } else {
            if (depth < 2) fail(where + ": malformed antecedent program (an operator lacks operands)");
            --depth;
            instruction.op =
                node.kind == AntecedentNode::Kind::And ? detail::OpCode::And : detail::OpCode::Or;
            (node.kind == AntecedentNode::Kind::And ? uses_and : uses_or) = true;
          }
          e_->program.push_back(instruction);
        }
        if (depth != 1)
          fail(where + (rule.antecedent.empty() ? ": the antecedent is empty"
                                                : ": malformed antecedent program (it leaves " +
                                                      std::to_string(depth) + " values)"));
        rs.program_size = static_cast<std::uint32_t>(e_->program.size() - rs.program_begin);
        rs.output_value_count =
            static_cast<std::uint32_t>(rule_output_values_.size() - rs.output_value_begin);
        if (block.enabled && uses_and && !block.conjunction)
          fail(where + " uses `and`, but " + block_name + " has no conjunction operator");
        if (block.enabled && uses_or && !block.disjunction)
          fail(where + " uses `or`, but " + block_name + " has no disjunction operator");

        if (rule.consequents.empty()) fail(where + ": the rule has no consequent");
        rs.consequent_begin = static_cast<std::uint32_t>(e_->consequents.size());
        for (const Proposition& p : rule.consequents) {
          if (p.variable < 0 || static_cast<std::size_t>(p.variable) >= model_.outputs.size())
            fail(where + ": the consequent refers to output variable #" + std::to_string(p.variable) +
                 ", but the engine has " + std::to_string(model_.outputs.size()) + " output variables");
          const OutputVariable& out = model_.outputs[static_cast<std::size_t>(p.variable)];
          if (p.term < 0 || static_cast<std::size_t>(p.term) >= out.terms.size())
            fail(where + ": the consequent refers to term #" + std::to_string(p.term) +
                 " of output variable '" + out.name + "', which has " + std::to_string(out.terms.size()) +
                 " terms");
          detail::ConsequentSpec cs;
          cs.output = p.variable;
          cs.term = p.term;
          cs.hedge_begin = add_hedges(p.hedges);
          cs.hedge_count = static_cast<std::uint32_t>(p.hedges.size());
          cs.output_enabled = out.enabled;
          e_->consequents.push_back(cs);
          if (block.enabled && out.enabled) {
            OutputUse& use = uses_[static_cast<std::size_t>(p.variable)];
            ++use.consequents;
            use.implications.push_back(block.implication);
            use.first_user = use.first_user.empty() ? where : use.first_user;
            use.blocks.push_back(block_name);
          }
          ++capacity_[static_cast<std::size_t>(p.variable)];
        }
        rs.consequent_count = static_cast<std::uint32_t>(rule.consequents.size());
        e_->rules.push_back(rs);
      }
      e_->blocks.push_back(spec);
    }
  }

  void compile_outputs() {
    for (std::size_t o = 0; o < model_.outputs.size(); ++o) {
      const OutputVariable& out = model_.outputs[o];
      const std::string where = "output variable '" + out.name + "'";
      check_terms(out.terms, out.name, model_);
      const OutputUse& use = uses_[o];
      detail::OutputSpec spec;
      spec.enabled = out.enabled;
      spec.minimum = out.minimum;
      spec.maximum = out.maximum;
      spec.lock_range = out.lock_range;
      spec.default_value = out.default_value;
      spec.lock_previous = out.lock_previous;
      spec.has_defuzzifier = out.defuzzifier.has_value();
      if (out.defuzzifier) spec.defuzzifier = *out.defuzzifier;
      spec.integral = spec.has_defuzzifier && is_integral(spec.defuzzifier.kind);
      spec.has_aggregation = out.aggregation.has_value();
      if (out.aggregation) spec.aggregation = *out.aggregation;
      for (const Term& term : out.terms) spec.terms.push_back(term.shape);
      spec.activation_capacity = capacity_[o];

      if (use.consequents > 0) {
        if (!spec.has_defuzzifier)
          fail(where + " has no defuzzifier, but " + use.first_user + " activates it");
        if (spec.integral) {
          for (std::size_t i = 0; i < use.implications.size(); ++i)
            if (!use.implications[i])
              fail(use.blocks[i] + " has no implication operator, but activates " + where + ", whose " +
                   std::string(name_of(spec.defuzzifier.kind)) + " defuzzifier needs one");
          if (!spec.has_aggregation && use.consequents > 1)
            fail(where + " has no aggregation operator, but " + std::to_string(use.consequents) +
                 " consequents activate it (fuzzylite would fail when two of them fire)");
        }
      }
      // Weighted outputs straight from the rules (OutputSpec::direct): not when a rule reads
      // the activations (chained inference) nor when a term's value may read the outputs
      // during defuzzification (a Function term).
      spec.direct = spec.enabled && spec.has_defuzzifier && !spec.integral && output_values_.empty() &&
                    std::none_of(spec.terms.begin(), spec.terms.end(),
                                 [](const TermShape& t) { return std::holds_alternative<Function>(t); });
      e_->any_direct = e_->any_direct || spec.direct;
      if (spec.integral) {
        const int resolution = spec.defuzzifier.resolution;
        if (resolution < 1 || resolution > kMaxResolution)
          fail(where + ": the defuzzifier's resolution must be between 1 and " +
               std::to_string(kMaxResolution) + ", not " + std::to_string(resolution));
        sample(spec, use);
      }
      e_->outputs.push_back(std::move(spec));
    }
  }

  // The sample points of fuzzylite's integral defuzzifiers: x_i = min + (i + 1/2) dx,
  // dx = (max - min) / resolution, i = 0 .. resolution-1; each term's membership at them.
  void sample(detail::OutputSpec& spec, const OutputUse& use) {
    spec.finite_range = std::isfinite(spec.minimum + spec.maximum);
    if (!spec.finite_range) return;  // fuzzylite's result is NaN whatever the fuzzy set
    spec.resolution = spec.defuzzifier.resolution;
    const auto resolution = static_cast<std::size_t>(spec.resolution);
    spec.padded = (resolution + detail::kPad - 1) / detail::kPad * detail::kPad;
    spec.dx = (spec.maximum - spec.minimum) / spec.resolution;
    spec.x.assign(spec.padded, 0.0);
    for (std::size_t i = 0; i < resolution; ++i)
      spec.x[i] = spec.minimum + (static_cast<double>(i) + 0.5) * spec.dx;
    spec.samples.assign(spec.padded * spec.terms.size(), 0.0);
    spec.dynamic_row.assign(spec.terms.size(), kNone);
    bool finite_non_negative = true;
    for (std::size_t t = 0; t < spec.terms.size(); ++t) {
      const auto* function = std::get_if<Function>(&spec.terms[t]);
      if (std::holds_alternative<Linear>(spec.terms[t]) || (function && reads_variables(function->program))) {
        // The "membership" of a Linear term, or of a formula over variables, depends on the
        // evaluation (inputs, the outputs' values): sampled at each one.
        spec.dynamic_row[t] = static_cast<std::int32_t>(spec.dynamic_rows++);
        finite_non_negative = false;
        continue;
      }
      double* row = spec.samples.data() + t * spec.padded;
      for (std::size_t i = 0; i < resolution; ++i) {
        row[i] = membership(spec.terms[t], spec.x[i]);
        finite_non_negative = finite_non_negative && std::isfinite(row[i]) && row[i] >= 0.0;
      }
    }
    if (spec.defuzzifier.kind == DefuzzifierKind::Bisector) {
      spec.samples_right.assign(spec.samples.size(), 0.0);
      for (std::size_t t = 0; t < spec.terms.size(); ++t) {
        if (spec.dynamic_row[t] != kNone) continue;
        double* row = spec.samples_right.data() + t * spec.padded;
        for (std::size_t j = 0; j < resolution; ++j) {
          row[resolution - 1 - j] =
              membership(spec.terms[t], spec.maximum - (static_cast<double>(j) + 0.5) * spec.dx);
          const double v = row[resolution - 1 - j];
          finite_non_negative = finite_non_negative && std::isfinite(v) && v >= 0.0;
        }
      }
    }
    bool one_implication = !use.implications.empty();
    for (const auto& implication : use.implications)
      one_implication = one_implication && implication == use.implications.front();
    if (one_implication && finite_non_negative && spec.has_aggregation &&
        spec.aggregation == SNorm::Maximum && spec.terms.size() <= detail::kMaxCombinedTerms) {
      const TNorm implication = *use.implications.front();
      if (implication == TNorm::Minimum || implication == TNorm::AlgebraicProduct) {
        spec.combine_by_term = true;
        spec.combined_implication = implication;
        spec.planned_combine = output_values_.empty();
        for (std::size_t t = 0; t < spec.terms.size(); ++t) {
          std::size_t first = spec.padded, last = 0;  // the nonzero samples [first, last)
          for (const std::vector<double>* rows : {&spec.samples, &spec.samples_right}) {
            if (rows->empty()) continue;
            const double* row = rows->data() + t * spec.padded;
            for (std::size_t i = 0; i < spec.padded; ++i)
              if (row[i] != 0.0) {
                first = std::min(first, i);
                last = std::max(last, i + 1);
              }
          }
          if (first >= last) first = last = 0;
          const std::size_t begin = first / detail::kLanes * detail::kLanes;
          const std::size_t end =
              std::min(spec.padded, (last + detail::kLanes - 1) / detail::kLanes * detail::kLanes);
          spec.support.push_back(begin);
          spec.support.push_back(std::max(begin, end));
        }
      }
    }
  }

  // The plan of each General, unchained block for the direct outputs (detail::DirectEntry).
  void plan_direct() {
    const std::size_t n_inputs = model_.inputs.size();
    for (detail::BlockSpec& block : e_->blocks) {
      block.planned = block.enabled && block.activation.kind == ActivationKind::General && !block.chained;
      if (!block.planned) continue;
      block.all_direct = true;
      block.group_begin = static_cast<std::uint32_t>(e_->direct_groups.size());
      for (std::size_t o = 0; o < e_->outputs.size(); ++o) {
        const detail::OutputSpec& out = e_->outputs[o];
        detail::DirectGroup group;
        group.output = static_cast<std::uint32_t>(o);
        group.begin = static_cast<std::uint32_t>(e_->direct_entries.size());
        for (std::uint32_t r = block.rule_begin; r < block.rule_begin + block.rule_count; ++r) {
          const detail::RuleSpec& rule = e_->rules[r];
          std::vector<Hedge> running;  // the hedges so far, as apply_hedges reads them
          for (std::uint32_t c = 0; c < rule.consequent_count; ++c) {
            const detail::ConsequentSpec& cs = e_->consequents[rule.consequent_begin + c];
            if (!cs.output_enabled) continue;
            running.insert(running.begin(), e_->hedges.begin() + cs.hedge_begin,
                           e_->hedges.begin() + cs.hedge_begin + cs.hedge_count);
            const detail::OutputSpec& target = e_->outputs[static_cast<std::size_t>(cs.output)];
            if (o == 0 && !target.direct && !target.planned_combine) block.all_direct = false;
            if (static_cast<std::size_t>(cs.output) != o || !(out.direct || out.planned_combine) ||
                !rule.enabled)
              continue;
            detail::DirectEntry entry;
            entry.rule = r;
            entry.hedge_begin = add_hedges(running);
            entry.hedge_count = static_cast<std::uint32_t>(running.size());
            entry.term = cs.term;
            const TermShape& term = out.terms[static_cast<std::size_t>(cs.term)];
            if (const auto* constant = std::get_if<Constant>(&term)) {
              entry.z_kind = detail::WeightedZ::Constant;
              entry.z = constant->value;
            } else if (const auto* linear = std::get_if<Linear>(&term)) {
              // membership_of(Linear): sum of c_i x_i over i < min(inputs, coefficients), plus
              // the last coefficient when there are more coefficients than inputs.
              entry.z_kind = detail::WeightedZ::Linear;
              entry.linear_begin = static_cast<std::uint32_t>(e_->linear_coefficients.size());
              entry.linear_count =
                  static_cast<std::uint32_t>(std::min(n_inputs, linear->coefficients.size()));
              e_->linear_coefficients.insert(e_->linear_coefficients.end(), linear->coefficients.begin(),
                                             linear->coefficients.begin() + entry.linear_count);
              entry.linear_constant = linear->coefficients.size() > n_inputs;
              if (entry.linear_constant) entry.z = linear->coefficients.back();
            }
            e_->direct_entries.push_back(entry);
          }
        }
        group.end = static_cast<std::uint32_t>(e_->direct_entries.size());
        if (group.end > group.begin) e_->direct_groups.push_back(group);
      }
      block.group_end = static_cast<std::uint32_t>(e_->direct_groups.size());
    }
  }

  void layout() {
    std::size_t reals = 0, ints = 0;
    const auto take_reals = [&](std::size_t n) {
      const std::size_t at = reals;
      reals += n;
      return at;
    };
    const auto take_ints = [&](std::size_t n) {
      const std::size_t at = ints;
      ints += n;
      return at;
    };
    e_->reals_inputs = take_reals(e_->inputs.size());
    e_->reals_values = take_reals(e_->value_count);
    e_->reals_rule_degree = take_reals(e_->rules.size());
    e_->reals_stack = take_reals(e_->max_stack);
    e_->reals_last_value = take_reals(e_->outputs.size());
    e_->reals_previous_value = take_reals(e_->outputs.size());
    e_->ints_rule_fired = take_ints(e_->rules.size());
    std::size_t max_block = 0;
    for (const auto& block : e_->blocks) max_block = std::max<std::size_t>(max_block, block.rule_count);
    e_->ints_heap = take_ints(max_block);
    for (detail::OutputSpec& out : e_->outputs) {
      out.reals_activation_degree = take_reals(out.activation_capacity);
      out.ints_activation_term = take_ints(out.activation_capacity);
      out.ints_activation_implication = take_ints(out.activation_capacity);
      out.ints_activation_count = take_ints(1);
      // Keep the sample buffers aligned to whole lanes (the kernels read them in blocks).
      reals = (reals + detail::kLanes - 1) / detail::kLanes * detail::kLanes;
      out.reals_aggregated = take_reals(out.padded);
      reals = (reals + detail::kLanes - 1) / detail::kLanes * detail::kLanes;
      out.reals_aggregated_right = take_reals(out.samples_right.empty() ? 0 : out.padded);
      out.reals_dynamic = take_reals(out.dynamic_rows * out.padded);
      out.reals_dynamic_right = take_reals(out.samples_right.empty() ? 0 : out.dynamic_rows * out.padded);
      out.reals_combined = take_reals(2 * out.terms.size());  // per term, then compacted
      out.reals_direct = take_reals(out.direct ? 2 : 0);
    }
    for (detail::ConsequentSpec& c : e_->consequents) {
      const detail::OutputSpec& out = e_->outputs[static_cast<std::size_t>(c.output)];
      c.reals_activation_degree = static_cast<std::uint32_t>(out.reals_activation_degree);
      c.ints_activation_term = static_cast<std::uint32_t>(out.ints_activation_term);
      c.ints_activation_implication = static_cast<std::uint32_t>(out.ints_activation_implication);
      c.ints_activation_count = static_cast<std::uint32_t>(out.ints_activation_count);
      c.direct = out.direct;
      c.combine = out.planned_combine;
      c.reals_combined = static_cast<std::uint32_t>(out.reals_combined);
      c.reals_direct = static_cast<std::uint32_t>(out.reals_direct);
      const TermShape& term = out.terms[static_cast<std::size_t>(c.term)];
      if (const auto* constant = std::get_if<Constant>(&term)) {
        c.z_kind = detail::WeightedZ::Constant;
        c.z = constant->value;
      } else if (std::holds_alternative<Linear>(term)) {
        c.z_kind = detail::WeightedZ::Linear;
      }
    }
    e_->reals_size = reals;
    e_->integers_size = ints;
  }

  const EngineModel& model_;
  detail::CompiledEngine* e_ = nullptr;
  std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> slots_;
  std::map<std::pair<std::int32_t, std::vector<Hedge>>, std::int32_t> hedged_;
  std::vector<detail::HedgedValue> hedged_values_;
  std::vector<double> constants_;
  std::vector<detail::OutputValue> output_values_;
  std::vector<std::uint32_t> rule_output_values_;  // per rule (RuleSpec::output_value_begin)
  std::vector<OutputUse> uses_ = std::vector<OutputUse>(model_.outputs.size());
  std::vector<std::size_t> capacity_ = std::vector<std::size_t>(model_.outputs.size(), 0);
};

}  // namespace

Engine::Engine(std::shared_ptr<const detail::CompiledEngine> compiled) : compiled_(std::move(compiled)) {}

Engine Engine::compile(const EngineModel& model) { return Engine(Compiler(model).run()); }

const EngineModel& Engine::model() const noexcept { return compiled_->model; }
std::size_t Engine::input_count() const noexcept { return compiled_->inputs.size(); }
std::size_t Engine::output_count() const noexcept { return compiled_->outputs.size(); }
std::size_t Engine::rule_count() const noexcept { return compiled_->rules.size(); }

Workspace::Workspace(const Engine& engine)
    : engine_(engine.compiled_),
      reals_(engine.compiled_->reals_size + detail::kLanes, 0.0),
      integers_(engine.compiled_->integers_size + 1, 0) {
  reset();
}

void Workspace::reset() noexcept {
  const detail::CompiledEngine& e = *engine_;
  const std::size_t constants = e.reals_values + e.slot_count + e.hedged_values.size();
  std::copy(e.constants.begin(), e.constants.end(), reals_.begin() + static_cast<std::ptrdiff_t>(constants));
  for (std::size_t o = 0; o < e.outputs.size(); ++o) {
    reals_[e.reals_last_value + o] = std::nan("");
    reals_[e.reals_previous_value + o] = std::nan("");
  }
}

}  // namespace fuzzynav::fuzzy
