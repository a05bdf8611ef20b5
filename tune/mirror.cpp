// SPDX-License-Identifier: GPL-3.0-or-later
#include "tune/mirror.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "dsl/mirror.hpp"

namespace fuzzynav::tune {

using fuzzy::EngineModel;
using fuzzy::MirrorMap;
using fuzzy::TermShape;

namespace {

struct SlotImage {
  std::size_t source;  // the slot of the mirrored term
  double sign;
};

// The mirror image of a term type under x -> -x: the image's type (TermShape index) and, for
// each of the image's slots (parameters then height, as list_parameters numbers them), the
// slot of the original and its sign. nullopt for Linear (no image, as in coverage).
std::optional<std::pair<std::size_t, std::vector<SlotImage>>> negated_layout(const TermShape& shape) {
  using namespace fuzzy;
  const std::size_t index = shape.index();
  const auto same = [&](std::vector<SlotImage> slots) {
    return std::optional(std::pair{index, std::move(slots)});
  };
  return std::visit(
      [&](const auto& t) -> std::optional<std::pair<std::size_t, std::vector<SlotImage>>> {
        using T = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<T, Gaussian> || std::is_same_v<T, Cosine> || std::is_same_v<T, Spike>)
          return same({{0, -1}, {1, 1}, {2, 1}});
        else if constexpr (std::is_same_v<T, Bell>)
          return same({{0, -1}, {1, 1}, {2, 1}, {3, 1}});
        else if constexpr (std::is_same_v<T, Triangle>)
          return same({{2, -1}, {1, -1}, {0, -1}, {3, 1}});
        else if constexpr (std::is_same_v<T, Trapezoid> || std::is_same_v<T, PiShape>)
          return same({{3, -1}, {2, -1}, {1, -1}, {0, -1}, {4, 1}});
        else if constexpr (std::is_same_v<T, Rectangle>)
          return same({{1, -1}, {0, -1}, {2, 1}});
        else if constexpr (std::is_same_v<T, Ramp> || std::is_same_v<T, Sigmoid> ||
                           std::is_same_v<T, Concave> || std::is_same_v<T, Binary>)
          return same({{0, -1}, {1, -1}, {2, 1}});
        else if constexpr (std::is_same_v<T, SShape>)
          return std::pair{TermShape(ZShape{}).index(), std::vector<SlotImage>{{1, -1}, {0, -1}, {2, 1}}};
        else if constexpr (std::is_same_v<T, ZShape>)
          return std::pair{TermShape(SShape{}).index(), std::vector<SlotImage>{{1, -1}, {0, -1}, {2, 1}}};
        else if constexpr (std::is_same_v<T, GaussianProduct>)
          return same({{2, -1}, {3, 1}, {0, -1}, {1, 1}, {4, 1}});
        else if constexpr (std::is_same_v<T, SigmoidDifference> || std::is_same_v<T, SigmoidProduct>)
          return same({{3, -1}, {2, -1}, {1, -1}, {0, -1}, {4, 1}});
        else if constexpr (std::is_same_v<T, Discrete>) {
          const std::size_t k = t.points.size();
          std::vector<SlotImage> slots;
          for (std::size_t i = 0; i < k; ++i) {
            slots.push_back({2 * (k - 1 - i), -1});
            slots.push_back({2 * (k - 1 - i) + 1, 1});
          }
          slots.push_back({2 * k, 1});
          return same(std::move(slots));
        } else if constexpr (std::is_same_v<T, Constant>)
          return same({{0, 1}});  // coverage compares memberships: a Constant is its own image
        else
          return std::nullopt;
      },
      shape);
}

std::vector<SlotImage> identity_layout(std::size_t slots) {
  std::vector<SlotImage> out;
  for (std::size_t k = 0; k < slots; ++k) out.push_back({k, 1});
  return out;
}

}  // namespace

MirrorTies mirror_ties(const EngineModel& model, std::span<const Parameter> parameters,
                       const std::vector<bool>& free) {
  std::string error;
  const std::optional<MirrorMap> mirror = dsl::declared_mirror(model, error);
  if (!error.empty()) throw TuneError(false, "--mirror: " + error);
  if (!mirror)
    throw TuneError(false,
                    "--mirror needs a mirror map in the rulebase's properties (JSON: \"properties\": "
                    "{\"mirror\": {\"course\": \"-course\", ...}}; FLL: a #@properties: line; "
                    "docs/rulebase-json.md)");
  const fuzzy::SymmetryReport symmetry = fuzzy::structural_symmetry(model, *mirror);
  if (!symmetry.unmirrored_terms.empty()) {
    std::string list;
    for (const auto& t : symmetry.unmirrored_terms) list += (list.empty() ? "" : ", ") + t.name;
    throw TuneError(false, "--mirror: terms without a mirror image under the mirror map: " + list +
                               " (their parameters cannot be tied; `fuzzynav validate --coverage` shows the "
                               "symmetry check)");
  }

  // Parameter index by site.
  std::map<std::tuple<int, std::size_t, std::size_t, std::size_t>, std::size_t> index;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const ParameterSite& s = parameters[i].site;
    index[{static_cast<int>(s.owner), s.variable, s.term, s.slot}] = i;
  }

  MirrorTies ties;
  ties.image.resize(parameters.size());
  for (std::size_t i = 0; i < parameters.size(); ++i) ties.image[i] = {i, 1.0};
  ties.description = dsl::describe_mirror(model, *mirror);
  if (!symmetry.unmirrored_rules.empty()) {
    std::string list;
    for (const auto& r : symmetry.unmirrored_rules) list += (list.empty() ? "" : ", ") + fuzzy::rule_label(r);
    ties.warnings.push_back(
        "--mirror: rule" + std::string(symmetry.unmirrored_rules.size() == 1 ? " " : "s ") + list +
        " have no mirror image: the tuned rulebase ties every mirrored parameter but keeps "
        "that asymmetry of the rules");
  }
  const auto asymmetric_at_start = [&](const fuzzy::RuleRef& r) {
    return std::find(symmetry.unmirrored_rules.begin(), symmetry.unmirrored_rules.end(), r) !=
           symmetry.unmirrored_rules.end();
  };

  const auto variables = [&](const auto& vars, const std::vector<MirrorMap::Entry>& map,
                             ParameterSite::Owner owner) {
    for (std::size_t v = 0; v < vars.size(); ++v) {
      const std::size_t target = map[v].target;
      const double sign = map[v].sign;
      const double tolerance = 1e-9 * std::max(1.0, std::fabs(vars[v].maximum - vars[v].minimum));
      for (std::size_t t = 0; t < vars[v].terms.size(); ++t) {
        if (target == v && sign > 0) continue;  // its own image
        const TermShape& shape = vars[v].terms[t].shape;
        std::optional<std::pair<std::size_t, std::vector<SlotImage>>> layout;
        if (sign < 0)
          layout = negated_layout(shape);
        else if (!std::holds_alternative<fuzzy::Linear>(shape))
          layout = std::pair{shape.index(), std::vector<SlotImage>{}};
        if (!layout)
          throw TuneError(false,
                          "--mirror: " + vars[v].name + "." + vars[v].terms[t].name + " has no mirror image");
        // This term's parameter values, by slot.
        std::vector<double> own;
        for (std::size_t k = 0;; ++k) {
          const auto found = index.find({static_cast<int>(owner), v, t, k});
          if (found == index.end()) break;
          own.push_back(parameters[found->second].value);
        }
        if (sign > 0) layout->second = identity_layout(own.size());
        // The first term of the image variable with that type and the mirrored values.
        std::optional<std::size_t> image;
        for (std::size_t u = 0; u < vars[target].terms.size() && !image; ++u) {
          if (vars[target].terms[u].shape.index() != layout->first) continue;
          bool same = true;
          for (std::size_t k = 0; k < layout->second.size() && same; ++k) {
            const auto found = index.find({static_cast<int>(owner), target, u, k});
            if (found == index.end() || layout->second[k].source >= own.size()) {
              same = false;
              break;
            }
            same = std::fabs(parameters[found->second].value -
                             layout->second[k].sign * own[layout->second[k].source]) <= tolerance;
          }
          if (same) image = u;
        }
        if (!image)
          throw TuneError(false, "--mirror: " + vars[v].name + "." + vars[v].terms[t].name +
                                     " has no term with the mirrored parameters in " + vars[target].name);
        for (std::size_t k = 0; k < layout->second.size(); ++k) {
          const std::size_t from = index.at({static_cast<int>(owner), v, t, layout->second[k].source});
          const std::size_t to = index.at({static_cast<int>(owner), target, *image, k});
          ties.image[from] = {to, layout->second[k].sign};
        }
      }
    }
  };
  variables(model.inputs, mirror->inputs, ParameterSite::Owner::Input);
  variables(model.outputs, mirror->outputs, ParameterSite::Owner::Output);

  // Rule weights: the image of rule r is the rule that stops being r's image when r's weight
  // changes (the structural check compares weights exactly), found by asking the check itself.
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const Parameter& p = parameters[i];
    if (p.site.owner != ParameterSite::Owner::Rule || !free[i]) continue;
    const fuzzy::Rule& rule = model.rule_blocks[p.site.variable].rules[p.site.term];
    if (!rule.enabled || !model.rule_blocks[p.site.variable].enabled) continue;
    if (asymmetric_at_start({p.site.variable, p.site.term})) continue;  // no image: its weight is its own
    EngineModel probe = model;
    double& weight = probe.rule_blocks[p.site.variable].rules[p.site.term].weight;
    weight = weight > 0.5 ? weight - 0.25 : weight + 0.25;
    fuzzy::SymmetryReport changed = fuzzy::structural_symmetry(probe, *mirror);
    std::erase_if(changed.unmirrored_rules, asymmetric_at_start);
    if (changed.unmirrored_rules.empty()) continue;  // its own image
    std::optional<std::size_t> other;
    for (const fuzzy::RuleRef& r : changed.unmirrored_rules)
      if (!(r.block == p.site.variable && r.rule == p.site.term))
        other = index.at({static_cast<int>(ParameterSite::Owner::Rule), r.block, r.rule, 0});
    if (!other || changed.unmirrored_rules.size() != 2)
      throw TuneError(false, "--mirror: the mirror image of " + p.name + "'s rule is not one rule");
    ties.image[i] = {*other, 1.0};
    ties.image[*other] = {i, 1.0};
  }

  // The map on parameters must be an involution (a term and its image map onto each other).
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const auto [j, sign] = ties.image[i];
    if (ties.image[j].first != i || ties.image[j].second != sign)
      throw TuneError(false, "--mirror: " + parameters[i].name + " and " + parameters[j].name +
                                 " are not each other's mirror image");
  }
  return ties;
}

}  // namespace fuzzynav::tune
