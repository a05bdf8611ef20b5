// SPDX-License-Identifier: GPL-3.0-or-later
#include "fuzzy_engine/coverage.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <queue>
#include <random>
#include <set>
#include <stdexcept>
#include <tuple>

#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/membership.hpp"
#include "fuzzy_engine/operators.hpp"

namespace fuzzynav::fuzzy {
namespace {

using interval::Interval;

constexpr double kInf = std::numeric_limits<double>::infinity();

double width_ratio(const Interval& part, const Interval& whole) {
  const double w = whole.hi - whole.lo;
  return w > 0 ? (part.hi - part.lo) / w : 1.0;
}

// Merges boxes that share a whole face, until no two do (a compact report of the leaves).
std::vector<Box> merge_boxes(std::vector<Box> boxes) {
  if (boxes.empty()) return boxes;
  const std::size_t dims = boxes.front().ranges.size();
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t d = 0; d < dims; ++d) {
      const auto key_less = [d, dims](const Box& a, const Box& b) {
        for (std::size_t k = 0; k < dims; ++k) {
          if (k == d) continue;
          if (a.ranges[k].lo != b.ranges[k].lo) return a.ranges[k].lo < b.ranges[k].lo;
          if (a.ranges[k].hi != b.ranges[k].hi) return a.ranges[k].hi < b.ranges[k].hi;
        }
        return a.ranges[d].lo < b.ranges[d].lo;
      };
      const auto same_key = [d, dims](const Box& a, const Box& b) {
        for (std::size_t k = 0; k < dims; ++k)
          if (k != d && (a.ranges[k].lo != b.ranges[k].lo || a.ranges[k].hi != b.ranges[k].hi)) return false;
        return true;
      };
      std::sort(boxes.begin(), boxes.end(), key_less);
      std::vector<Box> merged;
      merged.reserve(boxes.size());
      for (Box& b : boxes) {
        if (!merged.empty() && same_key(merged.back(), b) && merged.back().ranges[d].hi == b.ranges[d].lo) {
          merged.back().ranges[d].hi = b.ranges[d].hi;
          changed = true;
        } else {
          merged.push_back(std::move(b));
        }
      }
      boxes = std::move(merged);
    }
  }
  // Largest first: what a reader wants to see.
  std::sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) {
    double va = 1, vb = 1;
    for (std::size_t k = 0; k < a.ranges.size(); ++k) {
      va *= a.ranges[k].hi - a.ranges[k].lo;
      vb *= b.ranges[k].hi - b.ranges[k].lo;
    }
    return va > vb;
  });
  return boxes;
}

bool same_proposition(const Proposition& a, const Proposition& b) {
  return a.kind == b.kind && a.variable == b.variable && a.term == b.term && a.hedges == b.hedges;
}

bool pure_conjunction(const Rule& rule) {
  for (const AntecedentNode& node : rule.antecedent)
    if (node.kind == AntecedentNode::Kind::Or) return false;
  return !rule.propositions.empty();
}

const Rule& rule_of(const EngineModel& model, const RuleRef& ref) {
  return model.rule_blocks[ref.block].rules[ref.rule];
}

std::string term_name(const EngineModel& model, const Proposition& p) {
  const OutputVariable& out = model.outputs[static_cast<std::size_t>(p.variable)];
  std::string text;
  for (Hedge h : p.hedges) {
    switch (h) {
      case Hedge::Not:
        text += "not ";
        break;
      case Hedge::Very:
        text += "very ";
        break;
      case Hedge::Somewhat:
        text += "somewhat ";
        break;
      case Hedge::Extremely:
        text += "extremely ";
        break;
      case Hedge::Seldom:
        text += "seldom ";
        break;
      case Hedge::Any:
        text += "any ";
        break;
    }
  }
  if (p.term == kNoTerm) return text.empty() ? std::string("any") : text.substr(0, text.size() - 1);
  return text + out.terms[static_cast<std::size_t>(p.term)].name;
}

// The consequents of `a` and `b` that name the same output with terms whose centroids lie more
// than `separation` of the output's range apart (a hedged term counts as far from anything).
// `centroids[output][term]`: term_centroid of every output term, computed once (a rulebase of a
// thousand rules has a million pairs).
std::vector<std::string> consequent_conflicts(const EngineModel& model, const Rule& a, const Rule& b,
                                              double separation,
                                              const std::vector<std::vector<double>>& centroids) {
  std::vector<std::string> conflicts;
  for (const Proposition& pa : a.consequents)
    for (const Proposition& pb : b.consequents) {
      if (pa.variable != pb.variable || same_proposition(pa, pb)) continue;
      const OutputVariable& out = model.outputs[static_cast<std::size_t>(pa.variable)];
      const auto centroid = [&](const Proposition& p) {
        if (p.term == kNoTerm || !p.hedges.empty()) return std::numeric_limits<double>::quiet_NaN();
        return centroids[static_cast<std::size_t>(pa.variable)][static_cast<std::size_t>(p.term)];
      };
      const double distance = std::fabs(centroid(pa) - centroid(pb));
      const double width = out.maximum - out.minimum;
      if (!std::isnan(distance) && !(distance > separation * width)) continue;
      std::string text = out.name + ": " + term_name(model, pa) + " vs " + term_name(model, pb);
      if (!std::isnan(distance)) {
        char buffer[48];
        std::snprintf(buffer, sizeof buffer, " (%.3g apart)", distance);
        text += buffer;
      }
      conflicts.push_back(std::move(text));
    }
  return conflicts;
}

bool consequents_included(const Rule& inner, const Rule& outer) {
  for (const Proposition& p : inner.consequents) {
    bool found = false;
    for (const Proposition& q : outer.consequents) found = found || same_proposition(p, q);
    if (!found) return false;
  }
  return !inner.consequents.empty();
}

}  // namespace

// ---------------------------------------------------------------------------------------------

bool Box::contains(std::span<const double> point) const {
  if (point.size() != ranges.size()) return false;
  for (std::size_t k = 0; k < ranges.size(); ++k)
    if (!(point[k] >= ranges[k].lo && point[k] <= ranges[k].hi)) return false;
  return true;
}

double Box::volume_fraction(const Box& whole) const {
  double v = 1.0;
  for (std::size_t k = 0; k < ranges.size(); ++k) v *= width_ratio(ranges[k], whole.ranges[k]);
  return v;
}

Box input_box(const EngineModel& model) {
  Box box;
  for (const InputVariable& in : model.inputs) {
    if (!std::isfinite(in.minimum) || !std::isfinite(in.maximum) || !(in.minimum <= in.maximum))
      throw std::invalid_argument("input '" + in.name +
                                  "' has no finite range: coverage needs a bounded input box");
    box.ranges.push_back({in.minimum, in.maximum});
  }
  return box;
}

std::vector<RuleRef> active_rules(const EngineModel& model) {
  std::vector<RuleRef> rules;
  for (std::size_t b = 0; b < model.rule_blocks.size(); ++b) {
    if (!model.rule_blocks[b].enabled) continue;
    for (std::size_t r = 0; r < model.rule_blocks[b].rules.size(); ++r)
      if (model.rule_blocks[b].rules[r].enabled) rules.push_back({b, r});
  }
  return rules;
}

std::string rule_label(const RuleRef& rule) {
  return std::to_string(rule.block + 1) + "/" + std::to_string(rule.rule + 1);
}

// ---------------------------------------------------------------------------------------------

ActivationEvaluator::ActivationEvaluator(const EngineModel& model, std::vector<RuleRef> rules)
    : model_(&model), rules_(std::move(rules)) {
  std::map<std::pair<std::size_t, std::int32_t>, std::size_t> index;
  for (const RuleRef& ref : rules_) {
    if (ref.block >= model.rule_blocks.size() || ref.rule >= model.rule_blocks[ref.block].rules.size())
      throw std::invalid_argument("rule " + rule_label(ref) + " does not exist");
    const RuleBlock& block = model.rule_blocks[ref.block];
    const Rule& rule = block.rules[ref.rule];
    CompiledRule compiled;
    // An absent norm is an error fuzzylite reports only when a rule needs it; the analysis
    // falls back to MATLAB's and fuzzylite's usual choice.
    compiled.conjunction = block.conjunction.value_or(TNorm::Minimum);
    compiled.disjunction = block.disjunction.value_or(SNorm::Maximum);
    compiled.weight = rule.weight;
    compiled.program = rule.antecedent;
    for (const Proposition& p : rule.propositions) {
      if (p.kind == VariableKind::Output)
        throw std::invalid_argument("rule " + rule_label(ref) +
                                    " tests an output variable (chained inference): the coverage "
                                    "analysis covers rules over input variables only");
      if (p.variable < 0 || static_cast<std::size_t>(p.variable) >= model.inputs.size())
        throw std::invalid_argument("rule " + rule_label(ref) + " refers to a missing input");
      const auto input = static_cast<std::size_t>(p.variable);
      if (p.term != kNoTerm &&
          (p.term < 0 || static_cast<std::size_t>(p.term) >= model.inputs[input].terms.size()))
        throw std::invalid_argument("rule " + rule_label(ref) + " refers to a missing term");
      const auto key = std::pair{input, p.term};
      auto it = index.find(key);
      if (it == index.end()) {
        it = index.emplace(key, used_.size()).first;
        used_.push_back({input, p.term});
      }
      compiled.proposition_terms.push_back(it->second);
      compiled.proposition_hedges.push_back(p.hedges);
    }
    for (const AntecedentNode& node : compiled.program)
      if (node.kind == AntecedentNode::Kind::Proposition &&
          (node.proposition < 0 || static_cast<std::size_t>(node.proposition) >= rule.propositions.size()))
        throw std::invalid_argument("rule " + rule_label(ref) + " has a malformed antecedent");
    compiled_.push_back(std::move(compiled));
  }
}

void ActivationEvaluator::at(std::span<const double> inputs, std::span<double> activations) const {
  // Memberships of every used (input, term), once per point. Inputs are clamped into their
  // range where the variable locks it, as fuzzylite does.
  std::vector<double> clamped(inputs.begin(), inputs.end());
  for (std::size_t i = 0; i < clamped.size() && i < model_->inputs.size(); ++i)
    if (model_->inputs[i].lock_range)
      clamped[i] = std::clamp(clamped[i], model_->inputs[i].minimum, model_->inputs[i].maximum);
  std::vector<double> degree(used_.size());
  for (std::size_t k = 0; k < used_.size(); ++k) {
    const UsedTerm& u = used_[k];
    degree[k] = u.term == kNoTerm
                    ? 1.0
                    : fuzzy::membership(model_->inputs[u.input].terms[static_cast<std::size_t>(u.term)].shape,
                                        clamped[u.input], clamped);
  }
  std::vector<double> stack;
  for (std::size_t r = 0; r < compiled_.size(); ++r) {
    const CompiledRule& rule = compiled_[r];
    stack.clear();
    for (const AntecedentNode& node : rule.program) {
      if (node.kind == AntecedentNode::Kind::Proposition) {
        const auto p = static_cast<std::size_t>(node.proposition);
        double value = degree[rule.proposition_terms[p]];
        const std::vector<Hedge>& hedges = rule.proposition_hedges[p];
        for (auto h = hedges.rbegin(); h != hedges.rend(); ++h)
          value = fuzzy::hedge(*h, value);  // next to the term first
        stack.push_back(value);
      } else if (stack.size() >= 2) {
        const double b = stack.back();
        stack.pop_back();
        const double a = stack.back();
        stack.back() = node.kind == AntecedentNode::Kind::And ? fuzzy::tnorm(rule.conjunction, a, b)
                                                              : fuzzy::snorm(rule.disjunction, a, b);
      }
    }
    activations[r] = stack.size() == 1 ? rule.weight * stack.back() : 0.0;
  }
}

void ActivationEvaluator::bounds(const Box& box, std::span<Interval> activations) const {
  std::vector<Interval> ranges = box.ranges;
  for (std::size_t i = 0; i < ranges.size() && i < model_->inputs.size(); ++i)
    if (model_->inputs[i].lock_range) {
      ranges[i].lo = std::clamp(ranges[i].lo, model_->inputs[i].minimum, model_->inputs[i].maximum);
      ranges[i].hi = std::clamp(ranges[i].hi, model_->inputs[i].minimum, model_->inputs[i].maximum);
    }
  std::vector<Interval> degree(used_.size());
  for (std::size_t k = 0; k < used_.size(); ++k) {
    const UsedTerm& u = used_[k];
    degree[k] = u.term == kNoTerm ? Interval::point(1.0)
                                  : interval::membership(
                                        model_->inputs[u.input].terms[static_cast<std::size_t>(u.term)].shape,
                                        ranges[u.input], ranges);
  }
  std::vector<Interval> stack;
  for (std::size_t r = 0; r < compiled_.size(); ++r) {
    const CompiledRule& rule = compiled_[r];
    stack.clear();
    for (const AntecedentNode& node : rule.program) {
      if (node.kind == AntecedentNode::Kind::Proposition) {
        const auto p = static_cast<std::size_t>(node.proposition);
        stack.push_back(interval::hedges(rule.proposition_hedges[p], degree[rule.proposition_terms[p]]));
      } else if (stack.size() >= 2) {
        const Interval b = stack.back();
        stack.pop_back();
        const Interval a = stack.back();
        stack.back() = node.kind == AntecedentNode::Kind::And ? interval::tnorm(rule.conjunction, a, b)
                                                              : interval::snorm(rule.disjunction, a, b);
      }
    }
    activations[r] = stack.size() == 1 ? interval::scale(rule.weight, stack.back()) : Interval::point(0.0);
  }
}

// ---------------------------------------------------------------------------------------------
// Exact part

ExactCoverage::Node::Status ExactCoverage::status_at(std::span<const double> point) const {
  if (tree.empty()) return Node::Status::Undecided;
  std::size_t node = 0;
  while (tree[node].status == Node::Status::Split) {
    const Node& n = tree[node];
    const auto input = static_cast<std::size_t>(n.split_input);
    if (input >= point.size()) return Node::Status::Undecided;
    node = static_cast<std::size_t>(point[input] < n.split_at ? n.below : n.above);
  }
  return tree[node].status;
}

bool ExactCoverage::proven_covered(std::span<const double> point) const {
  return status_at(point) == Node::Status::Covered;
}

namespace {

struct Bounds {
  double lower = 0.0;  // of the strongest activation: max over rules of their lower bounds
  double upper = 0.0;  // max over rules of their upper bounds
  std::vector<Interval> rules;
};

Bounds evaluate(const ActivationEvaluator& evaluator, const Box& box) {
  Bounds b;
  b.rules.resize(evaluator.rules().size());
  evaluator.bounds(box, b.rules);
  b.lower = -kInf;
  b.upper = -kInf;
  for (const Interval& r : b.rules) {
    b.lower = std::max(b.lower, r.lo);
    b.upper = std::max(b.upper, r.hi);
  }
  if (b.rules.empty()) b.lower = b.upper = 0.0;
  return b;
}

// Inputs some rule uses, per rule (a split along an input no candidate rule reads changes nothing).
std::vector<std::vector<std::size_t>> inputs_per_rule(const EngineModel& model,
                                                      const std::vector<RuleRef>& rules) {
  std::vector<std::vector<std::size_t>> out;
  for (const RuleRef& ref : rules) {
    std::set<std::size_t> used;
    const Rule& rule = rule_of(model, ref);
    for (const Proposition& p : rule.propositions)
      if (p.kind == VariableKind::Input) used.insert(static_cast<std::size_t>(p.variable));
    // A Linear term reads every input (so may a Function).
    for (const Proposition& p : rule.propositions)
      if (p.kind == VariableKind::Input && p.term != kNoTerm &&
          (std::holds_alternative<Linear>(model.inputs[static_cast<std::size_t>(p.variable)]
                                              .terms[static_cast<std::size_t>(p.term)]
                                              .shape) ||
           std::holds_alternative<Function>(model.inputs[static_cast<std::size_t>(p.variable)]
                                                .terms[static_cast<std::size_t>(p.term)]
                                                .shape)))
        for (std::size_t i = 0; i < model.inputs.size(); ++i) used.insert(i);
    out.emplace_back(used.begin(), used.end());
  }
  return out;
}

}  // namespace

ExactCoverage exact_coverage(const EngineModel& model, const ExactCoverageOptions& options) {
  const Box whole = input_box(model);
  const ActivationEvaluator evaluator(model, active_rules(model));
  const auto rule_inputs = inputs_per_rule(model, evaluator.rules());
  const double threshold = options.threshold;
  using Status = ExactCoverage::Node::Status;

  ExactCoverage result;
  std::vector<Box> boxes;  // per tree node
  // Per tree node: the lower bound of the strongest activation, and the per-rule bounds while
  // the node waits in the queue (released when it is split or left: nr intervals per node
  // made 2.5 GB of a large budget).
  std::vector<double> node_lower;
  std::vector<Bounds> node_bounds;
  // Memory the search holds: every node (its box, its tree entry, its lower bound) and the
  // per-rule bounds of the nodes in the queue.
  const std::size_t node_bytes = sizeof(ExactCoverage::Node) + sizeof(Box) + sizeof(double) + sizeof(Bounds) +
                                 whole.ranges.size() * sizeof(Interval);
  const std::size_t bounds_bytes = evaluator.rules().size() * sizeof(Interval);
  std::size_t held_bytes = 0;
  const auto add_node = [&](Box box, Bounds bounds) {
    result.tree.push_back({});
    boxes.push_back(std::move(box));
    node_lower.push_back(bounds.lower);
    node_bounds.push_back(std::move(bounds));
    held_bytes += node_bytes + bounds_bytes;
    return static_cast<std::int32_t>(result.tree.size() - 1);
  };
  const auto release_bounds = [&](std::int32_t node) {
    std::vector<Interval>().swap(node_bounds[static_cast<std::size_t>(node)].rules);
    held_bytes -= bounds_bytes;
  };
  const auto classify = [&](const Bounds& b) {
    if (b.lower >= threshold) return Status::Covered;
    if (b.upper < threshold) return Status::Uncovered;
    return Status::Undecided;
  };

  add_node(whole, evaluate(evaluator, whole));
  result.evaluations = 1;
  result.tree[0].status = classify(node_bounds[0]);

  // Largest undecided boxes first, so a budget runs out on small boxes.
  using Item = std::pair<double, std::int32_t>;
  std::priority_queue<Item> queue;
  if (result.tree[0].status == Status::Undecided)
    queue.push({1.0, 0});
  else
    release_bounds(0);
  std::size_t iterations = 0;
  while (!queue.empty()) {
    if (++iterations % 64 == 0) {
      if (std::chrono::steady_clock::now() >= options.deadline) {
        result.time_exhausted = true;
        break;
      }
      if (options.progress)
        options.progress(
            {"exact", std::min(1.0, static_cast<double>(result.evaluations) /
                                        static_cast<double>(std::max<std::size_t>(1, options.box_budget)))});
    }
    // Two more nodes (and at most one trial pair beside them) must fit.
    if (held_bytes + 4 * (node_bytes + bounds_bytes) > options.memory_limit_bytes) {
      result.memory_exhausted = true;
      break;
    }
    const std::int32_t node = queue.top().second;
    queue.pop();
    const Box box = boxes[static_cast<std::size_t>(node)];
    const Bounds bounds = std::move(node_bounds[static_cast<std::size_t>(node)]);
    release_bounds(node);
    // Candidate inputs: those read by a rule that could still reach the threshold here.
    std::set<std::size_t> candidates;
    for (std::size_t r = 0; r < bounds.rules.size(); ++r)
      if (bounds.rules[r].hi >= threshold) candidates.insert(rule_inputs[r].begin(), rule_inputs[r].end());
    std::vector<std::size_t> splittable;
    for (std::size_t d : candidates)
      if (width_ratio(box.ranges[d], whole.ranges[d]) > options.min_width_fraction) splittable.push_back(d);
    if (splittable.empty()) continue;  // resolution reached: stays undecided
    if (result.evaluations + 2 * splittable.size() > options.box_budget) {
      result.budget_exhausted = true;
      break;
    }
    // Balanced splits converge much faster in several dimensions than greedy ones: try only the
    // candidates at least half as wide (relative to their range) as the widest, and keep the
    // split that decides the most volume, then the one that narrows the bounds most. (Measured
    // on rodic_mester.fll at a budget of 300000: undecided volume 0.4 % this way, 5.3 % trying
    // every input, 0.7 % always splitting the widest.)
    double widest = 0.0;
    for (std::size_t d : splittable) widest = std::max(widest, width_ratio(box.ranges[d], whole.ranges[d]));
    std::erase_if(splittable,
                  [&](std::size_t d) { return width_ratio(box.ranges[d], whole.ranges[d]) < 0.5 * widest; });
    struct Trial {
      std::size_t input;
      double at;
      Box halves[2];
      Bounds bounds[2];
      double decided;
      double gap;
    };
    std::optional<Trial> best;
    for (std::size_t d : splittable) {
      Trial t{d, 0.5 * (box.ranges[d].lo + box.ranges[d].hi), {box, box}, {}, 0.0, 0.0};
      t.halves[0].ranges[d].hi = t.at;
      t.halves[1].ranges[d].lo = t.at;
      for (int h = 0; h < 2; ++h) {
        t.bounds[h] = evaluate(evaluator, t.halves[h]);
        if (classify(t.bounds[h]) != Status::Undecided) t.decided += 0.5;
        t.gap += t.bounds[h].upper - t.bounds[h].lower;
      }
      result.evaluations += 2;
      if (!best || t.decided > best->decided || (t.decided == best->decided && t.gap < best->gap))
        best = std::move(t);
    }
    const double volume = box.volume_fraction(whole);
    const std::int32_t below = add_node(best->halves[0], best->bounds[0]);
    const std::int32_t above = add_node(best->halves[1], best->bounds[1]);
    auto& parent = result.tree[static_cast<std::size_t>(node)];
    parent.status = Status::Split;
    parent.split_input = static_cast<int>(best->input);
    parent.split_at = best->at;
    parent.below = below;
    parent.above = above;
    for (std::int32_t child : {below, above}) {
      const Status s = classify(node_bounds[static_cast<std::size_t>(child)]);
      result.tree[static_cast<std::size_t>(child)].status = s;
      if (s == Status::Undecided)
        queue.push({0.5 * volume, child});
      else
        release_bounds(child);
    }
  }
  node_bounds.clear();
  node_bounds.shrink_to_fit();

  std::vector<Box> uncovered;
  std::vector<Box> undecided;
  result.lowest_bound = kInf;
  for (std::size_t n = 0; n < result.tree.size(); ++n) {
    const Status s = result.tree[n].status;
    if (s == Status::Split) continue;
    result.lowest_bound = std::min(result.lowest_bound, node_lower[n]);
    if (s == Status::Uncovered) {
      result.uncovered_fraction += boxes[n].volume_fraction(whole);
      uncovered.push_back(boxes[n]);
    } else if (s == Status::Undecided) {
      result.undecided_fraction += boxes[n].volume_fraction(whole);
      undecided.push_back(boxes[n]);
    }
  }
  result.uncovered = merge_boxes(std::move(uncovered));
  result.undecided = merge_boxes(std::move(undecided));
  result.proven = result.uncovered.empty() && result.undecided.empty();
  return result;
}

namespace {

// Proves that one rule's activation stays below `threshold` on the whole box (true), or finds
// a point where it does not or runs out of budget (false). Needed where an input appears twice
// in a rule (`x is A and x is B`): the root box bound is then loose.
bool prove_rule_below(const EngineModel& model, const RuleRef& rule, const Box& whole, double threshold,
                      std::size_t budget) {
  const ActivationEvaluator evaluator(model, {rule});
  std::vector<Box> stack = {whole};
  std::vector<Interval> bound(1);
  std::vector<double> point(whole.ranges.size());
  std::vector<double> value(1);
  std::size_t spent = 0;
  while (!stack.empty()) {
    Box box = std::move(stack.back());
    stack.pop_back();
    if (++spent > budget) return false;
    evaluator.bounds(box, bound);
    if (bound[0].hi < threshold) continue;
    for (std::size_t i = 0; i < point.size(); ++i) point[i] = 0.5 * (box.ranges[i].lo + box.ranges[i].hi);
    evaluator.at(point, value);
    if (value[0] >= threshold) return false;  // a witness: the rule does reach the threshold
    std::size_t widest = 0;
    for (std::size_t i = 1; i < point.size(); ++i)
      if (width_ratio(box.ranges[i], whole.ranges[i]) > width_ratio(box.ranges[widest], whole.ranges[widest]))
        widest = i;
    if (width_ratio(box.ranges[widest], whole.ranges[widest]) < 1e-6) return false;  // cannot decide
    Box upper = box;
    box.ranges[widest].hi = point[widest];
    upper.ranges[widest].lo = point[widest];
    stack.push_back(std::move(box));
    stack.push_back(std::move(upper));
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Quasi-random sequence

QuasiRandom::QuasiRandom(std::size_t dims, std::uint64_t seed) : alpha_(dims), state_(dims) {
  // phi_d: the positive root of x^(d+1) = x + 1 (the generalised golden ratio); alpha_k =
  // phi_d^-(k+1) gives an additive recurrence with low discrepancy in d dimensions.
  double phi = 2.0;
  for (int k = 0; k < 100; ++k) phi = std::pow(1.0 + phi, 1.0 / static_cast<double>(dims + 1));
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (std::size_t k = 0; k < dims; ++k) {
    alpha_[k] = std::fmod(std::pow(1.0 / phi, static_cast<double>(k + 1)), 1.0);
    state_[k] = uniform(engine);  // Cranley-Patterson shift: a seeded, unbiased sequence
  }
}

void QuasiRandom::next(std::span<double> unit) {
  for (std::size_t k = 0; k < state_.size(); ++k) {
    unit[k] = state_[k];
    state_[k] += alpha_[k];
    if (state_[k] >= 1.0) state_[k] -= 1.0;
  }
}

// ---------------------------------------------------------------------------------------------
// Mirror maps

std::optional<MirrorMap> make_mirror_map(const EngineModel& model,
                                         const std::vector<std::pair<std::string, std::string>>& entries,
                                         std::string& error) {
  const auto find = [&](const std::string& name) -> std::optional<std::pair<bool, std::size_t>> {
    for (std::size_t i = 0; i < model.inputs.size(); ++i)
      if (model.inputs[i].name == name) return std::pair{false, i};
    for (std::size_t o = 0; o < model.outputs.size(); ++o)
      if (model.outputs[o].name == name) return std::pair{true, o};
    return std::nullopt;
  };
  MirrorMap map;
  std::vector<bool> input_set(model.inputs.size(), false);
  std::vector<bool> output_set(model.outputs.size(), false);
  for (std::size_t i = 0; i < model.inputs.size(); ++i) map.inputs.push_back({i, 1.0});
  for (std::size_t o = 0; o < model.outputs.size(); ++o) map.outputs.push_back({o, 1.0});
  struct Pending {
    bool output;
    std::size_t from, to;
    double sign;
  };
  std::vector<Pending> pending;
  for (const auto& [name, image_text] : entries) {
    const auto from = find(name);
    if (!from) {
      error = "mirror: '" + name + "' is not a variable of the rulebase";
      return std::nullopt;
    }
    std::string image = image_text;
    image.erase(0, image.find_first_not_of(" \t"));
    image.erase(image.find_last_not_of(" \t") + 1);
    double sign = 1.0;
    if (!image.empty() && (image[0] == '-' || image[0] == '+')) {
      sign = image[0] == '-' ? -1.0 : 1.0;
      image.erase(0, 1);
      image.erase(0, image.find_first_not_of(" \t"));
    }
    const auto to = find(image);
    if (!to) {
      error = "mirror: the image '" + image_text + "' of '" + name + "' is not a variable of the rulebase";
      return std::nullopt;
    }
    if (to->first != from->first) {
      error = "mirror: '" + name + "' and '" + image + "' must both be inputs or both be outputs";
      return std::nullopt;
    }
    auto& set = from->first ? output_set : input_set;
    if (set[from->second]) {
      error = "mirror: '" + name + "' is mapped twice";
      return std::nullopt;
    }
    set[from->second] = true;
    pending.push_back({from->first, from->second, to->second, sign});
  }
  for (const Pending& p : pending) (p.output ? map.outputs : map.inputs)[p.from] = {p.to, p.sign};
  // A swap declared one way implies the other way.
  for (const Pending& p : pending) {
    auto& set = p.output ? output_set : input_set;
    if (p.to != p.from && !set[p.to]) {
      (p.output ? map.outputs : map.inputs)[p.to] = {p.from, p.sign};
      set[p.to] = true;
    }
  }
  const auto check = [&](const std::vector<MirrorMap::Entry>& entries_of, auto names, auto range) -> bool {
    std::vector<bool> hit(entries_of.size(), false);
    for (std::size_t k = 0; k < entries_of.size(); ++k) {
      if (hit[entries_of[k].target]) {
        error = "mirror: two variables map onto '" + names(entries_of[k].target) +
                "' (the map must be a permutation)";
        return false;
      }
      hit[entries_of[k].target] = true;
      const auto [lo, hi] = range(k);
      const auto [tlo, thi] = range(entries_of[k].target);
      const double mlo = entries_of[k].sign > 0 ? lo : -hi;
      const double mhi = entries_of[k].sign > 0 ? hi : -lo;
      // Ranges are written with a few decimals: equal within 1e-9 of their width.
      const double tolerance = 1e-9 * std::max(1.0, std::fabs(hi - lo));
      if (!(std::fabs(mlo - tlo) <= tolerance && std::fabs(mhi - thi) <= tolerance)) {
        error = "mirror: the range of '" + names(k) + "' does not mirror onto the range of '" +
                names(entries_of[k].target) + "'";
        return false;
      }
    }
    return true;
  };
  if (!check(
          map.inputs, [&](std::size_t i) { return model.inputs[i].name; },
          [&](std::size_t i) {
            return std::pair{model.inputs[i].minimum, model.inputs[i].maximum};
          }))
    return std::nullopt;
  if (!check(
          map.outputs, [&](std::size_t o) { return model.outputs[o].name; },
          [&](std::size_t o) {
            return std::pair{model.outputs[o].minimum, model.outputs[o].maximum};
          }))
    return std::nullopt;
  return map;
}

std::optional<MirrorMap> parse_mirror_spec(const EngineModel& model, std::string_view spec,
                                           std::string& error) {
  std::vector<std::pair<std::string, std::string>> entries;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t comma = spec.find(',', start);
    std::string item(
        spec.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    start = comma == std::string_view::npos ? spec.size() + 1 : comma + 1;
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) continue;
    std::size_t at = item.find("<->");
    if (at != std::string::npos) {
      const std::string a = item.substr(0, at);
      const std::string b = item.substr(at + 3);
      entries.emplace_back(a, b);
      continue;
    }
    std::size_t length = 2;
    at = item.find("->");
    if (at == std::string::npos) {
      at = item.find('=');
      length = 1;
    }
    if (at == std::string::npos) {
      error = "mirror: '" + item + "' is not of the form a=[-]b, a->[-]b or a<->b";
      return std::nullopt;
    }
    std::string a = item.substr(0, at);
    a.erase(a.find_last_not_of(" \t") + 1);
    entries.emplace_back(a, item.substr(at + length));
  }
  for (auto& [a, b] : entries) {
    a.erase(0, a.find_first_not_of(" \t"));
    a.erase(a.find_last_not_of(" \t") + 1);
  }
  return make_mirror_map(model, entries, error);
}

double term_centroid(const Term& term, double minimum, double maximum) {
  if (!std::isfinite(minimum) || !std::isfinite(maximum) || !(minimum < maximum))
    return std::numeric_limits<double>::quiet_NaN();
  constexpr int kSamples = 1000;
  const double dx = (maximum - minimum) / kSamples;
  double area = 0.0;
  double moment = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const double x = minimum + (k + 0.5) * dx;
    const double y = fuzzy::membership(term.shape, x);
    if (!std::isfinite(y)) return std::numeric_limits<double>::quiet_NaN();
    area += y;
    moment += x * y;
  }
  return area > 0 ? moment / area : std::numeric_limits<double>::quiet_NaN();
}

namespace {

// image[v][t]: the term of the image variable whose membership function is term t's mirrored
// (mu'(sign * x) == mu(x) on a grid over the range), or -1.
std::vector<std::vector<std::int32_t>> term_images(const auto& variables,
                                                   const std::vector<MirrorMap::Entry>& map) {
  std::vector<std::vector<std::int32_t>> images(variables.size());
  constexpr int kGrid = 256;
  for (std::size_t v = 0; v < variables.size(); ++v) {
    const auto& var = variables[v];
    const auto& target = variables[map[v].target];
    images[v].assign(var.terms.size(), -1);
    if (!std::isfinite(var.minimum) || !std::isfinite(var.maximum)) continue;
    for (std::size_t t = 0; t < var.terms.size(); ++t) {
      if (std::holds_alternative<Linear>(var.terms[t].shape)) continue;
      for (std::size_t u = 0; u < target.terms.size() && images[v][t] < 0; ++u) {
        bool same = true;
        for (int k = 0; k <= kGrid && same; ++k) {
          const double x = var.minimum + (var.maximum - var.minimum) * k / kGrid;
          const double a = fuzzy::membership(var.terms[t].shape, x);
          const double b = fuzzy::membership(target.terms[u].shape, map[v].sign * x);
          // Parameters written with three decimals mirror exactly; 1e-9 allows for rounding.
          same = std::fabs(a - b) <= 1e-9;
        }
        if (same) images[v][t] = static_cast<std::int32_t>(u);
      }
    }
  }
  return images;
}

using CanonicalProposition = std::tuple<std::int32_t, std::int32_t, std::vector<Hedge>>;

struct CanonicalRule {
  bool conjunction;
  std::vector<CanonicalProposition> antecedent;  // sorted for a pure conjunction, else postfix order
  std::vector<AntecedentNode::Kind> program;
  std::vector<CanonicalProposition> consequents;  // sorted
  double weight;
  bool operator==(const CanonicalRule&) const = default;
};

CanonicalRule canonical(const Rule& rule) {
  CanonicalRule c{pure_conjunction(rule), {}, {}, {}, rule.weight};
  for (const AntecedentNode& node : rule.antecedent) {
    c.program.push_back(node.kind);
    if (node.kind == AntecedentNode::Kind::Proposition) {
      const Proposition& p = rule.propositions[static_cast<std::size_t>(node.proposition)];
      c.antecedent.emplace_back(p.variable, p.term, p.hedges);
    }
  }
  if (c.conjunction) {
    std::sort(c.antecedent.begin(), c.antecedent.end());
    c.program.clear();
  }
  for (const Proposition& p : rule.consequents) c.consequents.emplace_back(p.variable, p.term, p.hedges);
  std::sort(c.consequents.begin(), c.consequents.end());
  return c;
}

}  // namespace

SymmetryReport structural_symmetry(const EngineModel& model, const MirrorMap& mirror) {
  SymmetryReport report;
  const auto in_images = term_images(model.inputs, mirror.inputs);
  const auto out_images = term_images(model.outputs, mirror.outputs);
  for (std::size_t v = 0; v < model.inputs.size(); ++v)
    for (std::size_t t = 0; t < model.inputs[v].terms.size(); ++t)
      if (in_images[v][t] < 0)
        report.unmirrored_terms.push_back(
            {false, v, t, model.inputs[v].name + "." + model.inputs[v].terms[t].name});
  for (std::size_t v = 0; v < model.outputs.size(); ++v)
    for (std::size_t t = 0; t < model.outputs[v].terms.size(); ++t)
      if (out_images[v][t] < 0)
        report.unmirrored_terms.push_back(
            {true, v, t, model.outputs[v].name + "." + model.outputs[v].terms[t].name});
  const std::vector<RuleRef> rules = active_rules(model);
  std::vector<CanonicalRule> forms;
  for (const RuleRef& ref : rules) forms.push_back(canonical(rule_of(model, ref)));
  for (std::size_t r = 0; r < rules.size(); ++r) {
    Rule image = rule_of(model, rules[r]);
    bool mappable = true;
    const auto map_proposition = [&](Proposition& p, const std::vector<MirrorMap::Entry>& map,
                                     const std::vector<std::vector<std::int32_t>>& images) {
      const auto v = static_cast<std::size_t>(p.variable);
      if (p.term != kNoTerm) {
        p.term = images[v][static_cast<std::size_t>(p.term)];
        if (p.term < 0) mappable = false;
      }
      p.variable = static_cast<std::int32_t>(map[v].target);
    };
    for (Proposition& p : image.propositions) map_proposition(p, mirror.inputs, in_images);
    for (Proposition& p : image.consequents) map_proposition(p, mirror.outputs, out_images);
    bool found = false;
    if (mappable) {
      const CanonicalRule form = canonical(image);
      for (const CanonicalRule& other : forms) found = found || other == form;
    }
    if (!found) report.unmirrored_rules.push_back(rules[r]);
  }
  return report;
}

// ---------------------------------------------------------------------------------------------
// The whole analysis

std::size_t CoverageReport::findings() const {
  std::size_t n = exact.proven ? 0 : 1;
  for (const RuleStatistics& r : rule_statistics) n += r.dead ? 1 : 0;
  n += overlaps.size() + subsumed.size() + unused_terms.size();
  if (symmetry) {
    n += symmetry->unmirrored_rules.size();
    for (const SymmetryResult& s : symmetry->outputs) n += s.relative > options.symmetry_tolerance ? 1 : 0;
  }
  n += inconsistent_samples > 0 ? 1 : 0;
  return n;
}

namespace {

void symmetry_check(const EngineModel& model, const Box& box, const MirrorMap& mirror,
                    const OutputEvaluator& evaluate, const CoverageOptions& options, SymmetryReport& report) {
  const std::size_t ni = model.inputs.size();
  const std::size_t no = model.outputs.size();
  std::vector<double> x(ni), xm(ni), y(no), ym(no), unit(ni);
  // |out_target(mirror(x)) - sign * out(x)| for output o, or +inf when only one side is NaN.
  const auto asymmetry = [&](std::span<const double> at, std::size_t o, double& value, double& mirrored) {
    for (std::size_t i = 0; i < ni; ++i) xm[mirror.inputs[i].target] = mirror.inputs[i].sign * at[i];
    evaluate(at, y);
    evaluate(xm, ym);
    value = y[o];
    mirrored = ym[mirror.outputs[o].target];
    const double expected = mirror.outputs[o].sign * value;
    if (std::isnan(expected) && std::isnan(mirrored)) return 0.0;
    if (std::isnan(expected) || std::isnan(mirrored)) return kInf;
    return std::fabs(mirrored - expected);
  };
  if (options.symmetry_samples == 0) return;
  report.outputs.assign(no, {});
  for (std::size_t o = 0; o < no; ++o) report.outputs[o].output = o;
  QuasiRandom sequence(ni, options.seed + 1);
  for (std::size_t s = 0; s < options.symmetry_samples; ++s) {
    sequence.next(unit);
    for (std::size_t i = 0; i < ni; ++i)
      x[i] = box.ranges[i].lo + unit[i] * (box.ranges[i].hi - box.ranges[i].lo);
    for (std::size_t i = 0; i < ni; ++i) xm[mirror.inputs[i].target] = mirror.inputs[i].sign * x[i];
    evaluate(x, y);
    evaluate(xm, ym);
    for (std::size_t o = 0; o < no; ++o) {
      const double expected = mirror.outputs[o].sign * y[o];
      const double got = ym[mirror.outputs[o].target];
      double a = std::fabs(got - expected);
      if (std::isnan(expected) && std::isnan(got))
        a = 0.0;
      else if (std::isnan(a))
        a = kInf;
      if (a > report.outputs[o].asymmetry || report.outputs[o].at.empty()) {
        report.outputs[o].asymmetry = a;
        report.outputs[o].at = x;
        report.outputs[o].value = y[o];
        report.outputs[o].mirrored_value = got;
      }
    }
  }
  report.samples = options.symmetry_samples;
  // Refine each worst point by a compass search (the sample spacing hides narrow peaks).
  for (std::size_t o = 0; o < no; ++o) {
    SymmetryResult& r = report.outputs[o];
    if (r.at.empty() || !std::isfinite(r.asymmetry) || r.asymmetry == 0.0) continue;
    std::vector<double> best = r.at;
    double best_value = r.asymmetry;
    std::vector<double> step(ni);
    for (std::size_t i = 0; i < ni; ++i) step[i] = 0.02 * (box.ranges[i].hi - box.ranges[i].lo);
    for (int round = 0; round < 12; ++round) {
      bool improved = false;
      for (std::size_t i = 0; i < ni; ++i)
        for (double direction : {-1.0, 1.0}) {
          std::vector<double> trial = best;
          trial[i] = std::clamp(trial[i] + direction * step[i], box.ranges[i].lo, box.ranges[i].hi);
          double v = 0, m = 0;
          const double a = asymmetry(trial, o, v, m);
          if (a > best_value) {
            best_value = a;
            best = trial;
            r.value = v;
            r.mirrored_value = m;
            improved = true;
          }
        }
      if (!improved)
        for (double& s : step) s *= 0.5;
    }
    r.asymmetry = best_value;
    r.at = best;
  }
  for (std::size_t o = 0; o < no; ++o) {
    const double width = model.outputs[o].maximum - model.outputs[o].minimum;
    report.outputs[o].relative =
        std::isfinite(width) && width > 0 ? report.outputs[o].asymmetry / width : report.outputs[o].asymmetry;
  }
}

}  // namespace

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The activation degrees of `rules` at a point, from the compiled engine's trace: the degrees
// the engine itself computed (weight times antecedent) for this input. A block with
// Proportional activation normalises its degrees in the trace; its rules are evaluated from
// their antecedents instead (same membership and norm functions), as the analysis defines
// strength before any activation method.
class SampledActivations {
 public:
  SampledActivations(const Engine& engine, const std::vector<RuleRef>& rules)
      : engine_(engine), workspace_(engine), outputs_(engine.output_count()) {
    const EngineModel& model = engine.model();
    std::vector<double> probe(model.inputs.size());
    for (std::size_t i = 0; i < probe.size(); ++i) probe[i] = model.inputs[i].minimum;
    evaluate(engine_, probe, workspace_, outputs_, trace_);
    std::vector<RuleRef> own;
    for (const RuleRef& rule : rules) {
      const bool proportional =
          model.rule_blocks[rule.block].activation &&
          model.rule_blocks[rule.block].activation->kind == ActivationKind::Proportional;
      std::int64_t found = -1;
      for (std::size_t k = 0; k < trace_.rules.size() && !proportional; ++k)
        if (trace_.rules[k].block == rule.block && trace_.rules[k].rule == rule.rule)
          found = static_cast<std::int64_t>(k);
      if (found < 0) {
        from_.push_back({false, own.size()});
        own.push_back(rule);
      } else {
        from_.push_back({true, static_cast<std::size_t>(found)});
      }
    }
    if (!own.empty()) {
      own_ = std::make_unique<ActivationEvaluator>(model, own);
      own_values_.resize(own.size());
    }
  }

  void at(std::span<const double> inputs, std::span<double> activations) {
    workspace_.reset();  // each sample is a fresh evaluation (no lock-previous memory)
    evaluate(engine_, inputs, workspace_, outputs_, trace_);
    if (own_) own_->at(inputs, own_values_);
    for (std::size_t r = 0; r < from_.size(); ++r)
      activations[r] =
          from_[r].trace ? trace_.rules[from_[r].index].activation_degree : own_values_[from_[r].index];
  }

 private:
  struct Source {
    bool trace;
    std::size_t index;
  };
  const Engine& engine_;
  Workspace workspace_;
  std::vector<double> outputs_;
  Trace trace_;
  std::vector<Source> from_;
  std::unique_ptr<ActivationEvaluator> own_;
  std::vector<double> own_values_;
};

}  // namespace

CoverageReport analyze_coverage(const EngineModel& model, const CoverageOptions& options,
                                const MirrorMap* mirror, const OutputEvaluator& evaluator) {
  CoverageReport report;
  report.options = options;
  report.box = input_box(model);
  report.rules = active_rules(model);
  if (report.rules.empty()) throw std::invalid_argument("the rulebase has no enabled rule");
  const ActivationEvaluator activations(model, report.rules);  // bounds over the whole box
  const std::size_t ni = model.inputs.size();
  const std::size_t nr = report.rules.size();
  const double threshold = options.threshold;

  // The sampled part evaluates the compiled engine itself (the degrees it computes for the
  // outputs), so it checks the exact part's interval bounds against the real thing.
  const Engine engine = compile(model);
  SampledActivations sampled(engine, report.rules);

  const auto started = Clock::now();
  const Clock::time_point deadline = options.time_limit_s > 0.0
                                         ? started + std::chrono::duration_cast<Clock::duration>(
                                                         std::chrono::duration<double>(options.time_limit_s))
                                         : Clock::time_point::max();
  const auto mark_partial = [&](std::string reason) {
    if (!report.partial) report.partial_reason = std::move(reason);
    report.partial = true;
  };
  {
    ExactCoverageOptions exact;
    exact.threshold = threshold;
    exact.box_budget = options.box_budget;
    exact.min_width_fraction = options.min_width_fraction;
    exact.memory_limit_bytes = options.memory_limit_bytes;
    exact.deadline = deadline;
    exact.progress = options.progress;
    report.exact = exact_coverage(model, exact);
  }
  report.exact_seconds = seconds_since(started);
  if (report.exact.time_exhausted)
    mark_partial(
        "the time limit (" + std::to_string(static_cast<long long>(options.time_limit_s)) +
        " s) was reached in the exact part: its undecided boxes are larger than the budget would leave");
  else if (report.exact.memory_exhausted)
    mark_partial(
        "the memory limit (" + std::to_string(options.memory_limit_bytes >> 20) +
        " MiB) was reached in the exact part: its undecided boxes are larger than the budget would leave");

  // Exact per-rule maxima over the whole box.
  std::vector<Interval> root(nr);
  activations.bounds(report.box, root);
  report.rule_statistics.resize(nr);
  for (std::size_t r = 0; r < nr; ++r) {
    report.rule_statistics[r].rule = report.rules[r];
    report.rule_statistics[r].max_bound = root[r].hi;
    report.rule_statistics[r].dead = root[r].hi < threshold;
  }

  // Pairs whose consequents conflict, and subsumption candidates.
  struct Pair {
    std::size_t a, b;
    std::vector<std::string> conflicts;
    double degree = -1.0;
    std::vector<double> at;
  };
  std::vector<Pair> conflicting;
  struct Candidate {
    std::size_t rule, by;
    bool proven;
    bool held = true;
  };
  std::vector<Candidate> candidates;
  // Every ordered pair of rules: at most kMaxCoveragePairs (a rulebase with thousands of rules
  // would need gigabytes and hours); beyond it the overlap and subsumption checks are left out
  // and the report says so.
  const bool pairs_checked = nr * (nr - 1) <= kMaxCoveragePairs;
  if (!pairs_checked)
    mark_partial("the overlap and subsumption checks were left out: " + std::to_string(nr) +
                 " rules make more than " + std::to_string(kMaxCoveragePairs) + " rule pairs");
  std::vector<std::vector<double>> centroids;
  for (const OutputVariable& out : model.outputs) {
    centroids.emplace_back();
    for (const Term& term : out.terms)
      centroids.back().push_back(term_centroid(term, out.minimum, out.maximum));
  }
  for (std::size_t a = 0; a < nr && pairs_checked; ++a)
    for (std::size_t b = 0; b < nr; ++b) {
      if (a == b) continue;
      const Rule& ra = rule_of(model, report.rules[a]);
      const Rule& rb = rule_of(model, report.rules[b]);
      if (a < b) {
        auto conflicts = consequent_conflicts(model, ra, rb, options.conflict_separation, centroids);
        if (!conflicts.empty()) conflicting.push_back({a, b, std::move(conflicts), -1.0, {}});
      }
      // Is a subsumed by b? Same (or fewer) consequents, weight no larger, and b fires at least
      // as strongly: proven when b's conjunction is a sub-conjunction of a's (a T-norm of more
      // arguments is never larger) under the same T-norm, or b's is Minimum.
      if (!consequents_included(ra, rb) || ra.weight > rb.weight) continue;
      bool proven = false;
      const auto& ba = model.rule_blocks[report.rules[a].block];
      const auto& bb = model.rule_blocks[report.rules[b].block];
      const TNorm ta = ba.conjunction.value_or(TNorm::Minimum);
      const TNorm tb = bb.conjunction.value_or(TNorm::Minimum);
      if (pure_conjunction(ra) && pure_conjunction(rb) && (ta == tb || tb == TNorm::Minimum)) {
        proven = true;
        for (const Proposition& pb : rb.propositions) {
          bool found = false;
          for (const Proposition& pa : ra.propositions) found = found || same_proposition(pa, pb);
          proven = proven && found;
        }
      }
      candidates.push_back({a, b, proven});
    }

  // The pairs each rule takes part in, so that a sample visits only the pairs of rules that
  // fire there (a pair's degree and a subsumption's test change only where its rules fire).
  std::vector<std::vector<std::size_t>> conflicts_of(nr), candidates_of(nr);
  for (std::size_t k = 0; k < conflicting.size(); ++k) conflicts_of[conflicting[k].a].push_back(k);
  for (std::size_t k = 0; k < candidates.size(); ++k)
    if (!candidates[k].proven) candidates_of[candidates[k].rule].push_back(k);

  // Sampling.
  std::vector<double> unit(ni), x(ni), act(nr);
  std::vector<std::size_t> firing;
  firing.reserve(nr);
  std::vector<std::size_t> strongest_count(nr, 0);
  std::vector<double> max_sampled(nr, -kInf);
  std::vector<std::vector<double>> max_at(nr);
  QuasiRandom sequence(ni, options.seed);
  const auto sampling_started = Clock::now();
  const auto too_close = [&](const std::vector<double>& p, const std::vector<double>& q) {
    for (std::size_t i = 0; i < ni; ++i) {
      const double w = report.box.ranges[i].hi - report.box.ranges[i].lo;
      if (w > 0 && std::fabs(p[i] - q[i]) > 0.05 * w) return false;
    }
    return true;
  };
  std::size_t taken = 0;
  for (std::size_t s = 0; s < options.samples; ++s) {
    if (s % 1024 == 0 && s > 0) {
      if (Clock::now() >= deadline) {
        mark_partial("the time limit (" + std::to_string(static_cast<long long>(options.time_limit_s)) +
                     " s) was reached while sampling: " + std::to_string(s) + " of " +
                     std::to_string(options.samples) + " samples taken");
        break;
      }
      if (options.progress)
        options.progress({"sampled", static_cast<double>(s) / static_cast<double>(options.samples)});
    }
    ++taken;
    sequence.next(unit);
    for (std::size_t i = 0; i < ni; ++i)
      x[i] = report.box.ranges[i].lo + unit[i] * (report.box.ranges[i].hi - report.box.ranges[i].lo);
    sampled.at(x, act);
    std::size_t best = 0;
    for (std::size_t r = 1; r < nr; ++r)
      if (act[r] > act[best]) best = r;
    const double strongest = act[best];
    ++strongest_count[best];
    for (std::size_t r = 0; r < nr; ++r)
      if (act[r] > max_sampled[r]) {
        max_sampled[r] = act[r];
        max_at[r] = x;
      }
    if (strongest < threshold) {
      ++report.samples_below;
      if (report.exact.status_at(x) == ExactCoverage::Node::Status::Covered) ++report.inconsistent_samples;
    } else if (report.exact.status_at(x) == ExactCoverage::Node::Status::Uncovered) {
      ++report.inconsistent_samples;
    }
    // Keep the worst points, at most one per neighbourhood.
    if (report.worst.size() < options.worst_points || strongest < report.worst.back().strongest) {
      bool replaced = false;
      bool dominated = false;
      for (SampledPoint& w : report.worst)
        if (too_close(w.inputs, x)) {
          if (strongest < w.strongest) {
            w = {x, strongest, best};
            replaced = true;
          } else {
            dominated = true;
          }
          break;
        }
      if (!replaced && !dominated) {
        report.worst.push_back({x, strongest, best});
        if (report.worst.size() > options.worst_points) {
          std::sort(report.worst.begin(), report.worst.end(),
                    [](const SampledPoint& a, const SampledPoint& b) { return a.strongest < b.strongest; });
          report.worst.pop_back();
        }
      }
      std::sort(report.worst.begin(), report.worst.end(),
                [](const SampledPoint& a, const SampledPoint& b) { return a.strongest < b.strongest; });
    }
    firing.clear();
    for (std::size_t r = 0; r < nr; ++r)
      if (act[r] > 0.0) firing.push_back(r);
    for (std::size_t a : firing) {
      for (std::size_t k : conflicts_of[a]) {
        Pair& p = conflicting[k];
        const double d = std::min(act[p.a], act[p.b]);
        if (d > p.degree) {
          p.degree = d;
          p.at = x;
        }
      }
      for (std::size_t k : candidates_of[a]) {
        Candidate& c = candidates[k];
        // 1e-12: the same degree computed along two rules' different evaluation orders.
        if (c.held && act[c.by] < act[c.rule] - 1e-12) c.held = false;
      }
    }
  }
  // A pair whose rules never both fired has degree 0 (no sample had them overlap).
  for (Pair& p : conflicting)
    if (p.degree < 0.0) p.degree = 0.0;
  report.samples = taken;
  report.sampled_seconds = seconds_since(sampling_started);
  report.sampled_fraction =
      taken > 0 ? static_cast<double>(report.samples_below) / static_cast<double>(taken) : 0.0;
  for (std::size_t r = 0; r < nr; ++r) {
    RuleStatistics& st = report.rule_statistics[r];
    // The root bound is exact for a conjunction over distinct inputs; otherwise settle a rule
    // that no sample saw reach the threshold with its own search.
    if (!st.dead && max_sampled[r] < threshold && Clock::now() < deadline)
      st.dead = prove_rule_below(model, report.rules[r], report.box, threshold, 20'000);
    st.strongest_fraction =
        taken > 0 ? static_cast<double>(strongest_count[r]) / static_cast<double>(taken) : 0.0;
    st.max_sampled = taken > 0 ? max_sampled[r] : 0.0;
    st.max_sampled_at = max_at[r];
  }
  for (Pair& p : conflicting)
    if (p.degree > options.overlap_threshold)
      report.overlaps.push_back({report.rules[p.a], report.rules[p.b], p.degree, p.at, p.conflicts});
  std::sort(report.overlaps.begin(), report.overlaps.end(),
            [](const Overlap& a, const Overlap& b) { return a.degree > b.degree; });

  // Subsumption: each redundant rule once, with a proven witness if there is one. Two rules
  // that subsume each other are equivalent: only the later one is reported, as subsumed by the
  // earlier one.
  const auto valid = [](const Candidate& c) { return c.proven || c.held; };
  // The valid (rule, by) pairs, and each rule's candidates: linear in the candidates, not
  // quadratic (thousands of rules made this loop the analysis's longest part).
  std::set<std::pair<std::size_t, std::size_t>> valid_pairs;
  std::vector<std::vector<const Candidate*>> by_rule(nr);
  for (const Candidate& c : candidates)
    if (valid(c)) {
      valid_pairs.insert({c.rule, c.by});
      by_rule[c.rule].push_back(&c);
    }
  for (std::size_t a = 0; a < nr; ++a) {
    if (report.rule_statistics[a].dead) continue;  // reported as dead already
    const Candidate* witness = nullptr;
    for (const Candidate* c : by_rule[a]) {
      const bool mutual = valid_pairs.count({c->by, a}) > 0;
      if (mutual && a < c->by) continue;
      if (!witness || (c->proven && !witness->proven)) witness = c;
    }
    if (witness) report.subsumed.push_back({report.rules[a], report.rules[witness->by], witness->proven});
  }

  // Unused terms.
  std::vector<std::vector<bool>> used_in(model.inputs.size()), used_out(model.outputs.size());
  for (std::size_t i = 0; i < model.inputs.size(); ++i)
    used_in[i].assign(model.inputs[i].terms.size(), false);
  for (std::size_t o = 0; o < model.outputs.size(); ++o)
    used_out[o].assign(model.outputs[o].terms.size(), false);
  for (const RuleRef& ref : report.rules) {
    const Rule& rule = rule_of(model, ref);
    for (const Proposition& p : rule.propositions)
      if (p.term != kNoTerm)
        used_in[static_cast<std::size_t>(p.variable)][static_cast<std::size_t>(p.term)] = true;
    for (const Proposition& p : rule.consequents)
      if (p.term != kNoTerm && p.variable >= 0 &&
          static_cast<std::size_t>(p.variable) < model.outputs.size() && p.term >= 0 &&
          static_cast<std::size_t>(p.term) < used_out[static_cast<std::size_t>(p.variable)].size())
        used_out[static_cast<std::size_t>(p.variable)][static_cast<std::size_t>(p.term)] = true;
  }
  for (std::size_t i = 0; i < model.inputs.size(); ++i)
    for (std::size_t t = 0; t < used_in[i].size(); ++t)
      if (!used_in[i][t] && model.inputs[i].enabled)
        report.unused_terms.push_back(
            {false, i, t, model.inputs[i].name + "." + model.inputs[i].terms[t].name});
  for (std::size_t o = 0; o < model.outputs.size(); ++o)
    for (std::size_t t = 0; t < used_out[o].size(); ++t)
      if (!used_out[o][t] && model.outputs[o].enabled)
        report.unused_terms.push_back(
            {true, o, t, model.outputs[o].name + "." + model.outputs[o].terms[t].name});

  if (mirror) {
    report.symmetry = structural_symmetry(model, *mirror);
    const auto symmetry_started = Clock::now();
    if (evaluator) {
      symmetry_check(model, report.box, *mirror, evaluator, options, *report.symmetry);
    } else {
      Workspace workspace(engine);
      const OutputEvaluator native = [&](std::span<const double> in, std::span<double> out) {
        workspace.reset();  // no lock-previous memory from one point to the next
        evaluate(engine, in, workspace, out);
      };
      symmetry_check(model, report.box, *mirror, native, options, *report.symmetry);
    }
    report.symmetry_seconds = seconds_since(symmetry_started);
  }
  return report;
}

}  // namespace fuzzynav::fuzzy
