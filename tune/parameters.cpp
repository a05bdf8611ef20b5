// SPDX-License-Identifier: GPL-3.0-or-later
#include "tune/parameters.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <tuple>
#include <type_traits>

#include "common/diagnostic.hpp"
#include "fuzzy_engine/coverage.hpp"
#include "fuzzy_engine/names.hpp"
#include "tune/mirror.hpp"

namespace fuzzynav::tune {

using fuzzy::EngineModel;
using fuzzy::TermShape;

std::string_view name_of(ParameterKind kind) {
  switch (kind) {
    case ParameterKind::Location:
      return "location";
    case ParameterKind::Width:
      return "width";
    case ParameterKind::Slope:
      return "slope";
    case ParameterKind::Membership:
      return "membership";
    case ParameterKind::Coefficient:
      return "coefficient";
    case ParameterKind::Weight:
      return "weight";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------
// The parameters of each term type

namespace {

constexpr ParameterKind L = ParameterKind::Location;
constexpr ParameterKind W = ParameterKind::Width;
constexpr ParameterKind S = ParameterKind::Slope;
constexpr ParameterKind M = ParameterKind::Membership;
constexpr ParameterKind C = ParameterKind::Coefficient;

struct Slot {
  std::string name;
  ParameterKind kind;
  double* value;
};

// The parameters of a term in fuzzylite's order, then its height. `inputs`: the model's input
// count (names Linear's coefficients).
std::vector<Slot> slots_of(TermShape& shape, std::size_t inputs) {
  std::vector<Slot> s;
  std::visit(
      [&](auto& t) {
        using T = std::decay_t<decltype(t)>;
        using namespace fuzzy;
        if constexpr (std::is_same_v<T, Bell>)
          s = {{"center", L, &t.center}, {"width", W, &t.width}, {"slope", S, &t.slope}};
        else if constexpr (std::is_same_v<T, Binary>)
          s = {{"start", L, &t.start}, {"direction", L, &t.direction}};
        else if constexpr (std::is_same_v<T, Concave>)
          s = {{"inflection", L, &t.inflection}, {"end", L, &t.end}};
        else if constexpr (std::is_same_v<T, Constant>)
          s = {{"value", L, &t.value}};
        else if constexpr (std::is_same_v<T, Cosine>)
          s = {{"center", L, &t.center}, {"width", W, &t.width}};
        else if constexpr (std::is_same_v<T, Discrete>) {
          for (std::size_t i = 0; i < t.points.size(); ++i) {
            s.push_back({"x_" + std::to_string(i + 1), L, &t.points[i].first});
            s.push_back({"y_" + std::to_string(i + 1), M, &t.points[i].second});
          }
        } else if constexpr (std::is_same_v<T, Gaussian>)
          s = {{"mean", L, &t.mean}, {"standard_deviation", W, &t.standard_deviation}};
        else if constexpr (std::is_same_v<T, GaussianProduct>)
          s = {{"mean_a", L, &t.mean_a},
               {"standard_deviation_a", W, &t.standard_deviation_a},
               {"mean_b", L, &t.mean_b},
               {"standard_deviation_b", W, &t.standard_deviation_b}};
        else if constexpr (std::is_same_v<T, Linear>) {
          for (std::size_t i = 0; i < t.coefficients.size(); ++i)
            s.push_back({i < inputs ? "coefficient_" + std::to_string(i + 1) : std::string("constant"), C,
                         &t.coefficients[i]});
        } else if constexpr (std::is_same_v<T, PiShape>)
          s = {{"bottom_left", L, &t.bottom_left},
               {"top_left", L, &t.top_left},
               {"top_right", L, &t.top_right},
               {"bottom_right", L, &t.bottom_right}};
        else if constexpr (std::is_same_v<T, Ramp> || std::is_same_v<T, Rectangle> ||
                           std::is_same_v<T, SShape> || std::is_same_v<T, ZShape>)
          s = {{"start", L, &t.start}, {"end", L, &t.end}};
        else if constexpr (std::is_same_v<T, Sigmoid>)
          s = {{"inflection", L, &t.inflection}, {"slope", S, &t.slope}};
        else if constexpr (std::is_same_v<T, SigmoidDifference> || std::is_same_v<T, SigmoidProduct>)
          s = {{"left", L, &t.left},
               {"rising", S, &t.rising},
               {"falling", S, &t.falling},
               {"right", L, &t.right}};
        else if constexpr (std::is_same_v<T, Spike>)
          s = {{"center", L, &t.center}, {"width", W, &t.width}};
        else if constexpr (std::is_same_v<T, Trapezoid>)
          s = {{"vertex_a", L, &t.vertex_a},
               {"vertex_b", L, &t.vertex_b},
               {"vertex_c", L, &t.vertex_c},
               {"vertex_d", L, &t.vertex_d}};
        else if constexpr (std::is_same_v<T, Triangle>)
          s = {{"vertex_a", L, &t.vertex_a}, {"vertex_b", L, &t.vertex_b}, {"vertex_c", L, &t.vertex_c}};
        if constexpr (requires { t.height; }) s.push_back({"height", M, &t.height});
      },
      shape);
  return s;
}

double* slot_pointer(TermShape& shape, std::size_t slot) {
  if (auto* d = std::get_if<fuzzy::Discrete>(&shape)) {
    if (slot == 2 * d->points.size()) return &d->height;
    return slot % 2 == 0 ? &d->points[slot / 2].first : &d->points[slot / 2].second;
  }
  if (auto* l = std::get_if<fuzzy::Linear>(&shape)) return &l->coefficients[slot];
  return slots_of(shape, 0)[slot].value;
}

// Each term type's own order (chains of slot indices whose order the start fixes) and its
// position on the axis (the slots that order the terms of a variable: first and last).
struct TypeLayout {
  std::vector<std::vector<std::size_t>> chains;
  std::optional<std::pair<std::size_t, std::size_t>> position;
};

TypeLayout layout_of(const TermShape& shape) {
  return std::visit(
      [](const auto& t) -> TypeLayout {
        using T = std::decay_t<decltype(t)>;
        using namespace fuzzy;
        using P = std::pair<std::size_t, std::size_t>;
        if constexpr (std::is_same_v<T, Gaussian> || std::is_same_v<T, Bell> || std::is_same_v<T, Cosine> ||
                      std::is_same_v<T, Spike> || std::is_same_v<T, Sigmoid> || std::is_same_v<T, Constant>)
          return {{}, P{0, 0}};
        else if constexpr (std::is_same_v<T, Triangle>)
          return {{{0, 1, 2}}, P{1, 1}};
        else if constexpr (std::is_same_v<T, Trapezoid> || std::is_same_v<T, PiShape>)
          return {{{0, 1, 2, 3}}, P{1, 2}};
        else if constexpr (std::is_same_v<T, Rectangle>)
          return {{{0, 1}}, P{0, 1}};
        else if constexpr (std::is_same_v<T, Ramp> || std::is_same_v<T, SShape> || std::is_same_v<T, Concave>)
          return {{{0, 1}}, P{1, 1}};  // where it reaches its height
        else if constexpr (std::is_same_v<T, ZShape>)
          return {{{0, 1}}, P{0, 0}};  // where it starts to fall
        else if constexpr (std::is_same_v<T, Binary>)
          return {{{0, 1}}, P{0, 0}};
        else if constexpr (std::is_same_v<T, GaussianProduct>)
          return {{{0, 2}}, P{0, 2}};
        else if constexpr (std::is_same_v<T, SigmoidDifference> || std::is_same_v<T, SigmoidProduct>)
          return {{{0, 3}}, P{0, 3}};
        else if constexpr (std::is_same_v<T, Discrete>) {
          std::vector<std::size_t> xs;
          for (std::size_t i = 0; i < t.points.size(); ++i) xs.push_back(2 * i);
          return {{xs}, std::nullopt};
        } else
          return {{}, std::nullopt};  // Linear
      },
      shape);
}

struct Bounds {
  double lower, upper;
};

// 10^d for 6 significant decimals of the parameter's scale (its variable's range width; its own
// value for slopes and Linear coefficients), or 0: no rounding (no finite scale).
double rounding_scale_of(const Parameter& p) {
  double scale = p.scale;
  if (p.kind == ParameterKind::Slope || p.kind == ParameterKind::Coefficient)
    scale = std::max(std::fabs(p.value), 1e-300);
  if (!std::isfinite(scale) || !(scale > 0)) return 0.0;
  const int decimals = std::clamp(6 - static_cast<int>(std::floor(std::log10(scale))), 0, 15);
  return std::pow(10.0, decimals);
}

// Bounds on that grid (nearest: monotone, so they still hold the start, which is on it, and
// stay inside a range whose ends are on it), so that they print as they were meant: 1.6, not
// 1.6000000000000001.
void round_bounds(Parameter& p) {
  const double r = rounding_scale_of(p);
  if (r == 0.0 || p.lower == p.upper) return;
  const double lower = std::round(p.lower * r) / r, upper = std::round(p.upper * r) / r;
  if (lower <= p.value && p.value <= upper && lower < upper &&
      (p.kind != ParameterKind::Width || lower > 0)) {
    p.lower = lower + 0.0;
    p.upper = upper + 0.0;
  }
}

Bounds default_bounds(ParameterKind kind, double v, double minimum, double maximum, double fraction) {
  const double width = maximum - minimum;
  if (!std::isfinite(v)) return {v, v};
  switch (kind) {
    case ParameterKind::Location: {
      if (!std::isfinite(width) || !(width > 0)) return {v, v};
      return {std::max(std::min(v, minimum), v - fraction * width),
              std::min(std::max(v, maximum), v + fraction * width)};
    }
    case ParameterKind::Width: {
      if (!std::isfinite(width) || !(width > 0) || !(v > 0)) return {v, v};
      // Positive: never below kMinExtent of the range (or the start, if narrower).
      return {std::max(v - fraction * width, std::min(v, kMinExtent * width)), v + fraction * width};
    }
    case ParameterKind::Slope: {
      if (v == 0) return {v, v};
      const double a = v * std::max(1.0 - fraction, 0.05), b = v * (1.0 + fraction);
      return {std::min(a, b), std::max(a, b)};
    }
    case ParameterKind::Membership:
    case ParameterKind::Weight: {
      if (v < 0 || v > 1) return {std::max(0.0, v - fraction * std::fabs(v)), v + fraction * std::fabs(v)};
      return {std::max(0.0, v - fraction), std::min(1.0, v + fraction)};
    }
    case ParameterKind::Coefficient: {
      const double step = fraction * std::max(std::fabs(v), 1.0);
      return {v - step, v + step};
    }
  }
  return {v, v};
}

template <typename Variable>
void add_variable_parameters(std::vector<Parameter>& out, const Variable& var, ParameterSite::Owner owner,
                             std::size_t index, std::size_t inputs, double fraction) {
  const double width = var.maximum - var.minimum;
  for (std::size_t t = 0; t < var.terms.size(); ++t) {
    TermShape shape = var.terms[t].shape;  // slots_of needs a mutable shape
    const std::vector<Slot> slots = slots_of(shape, inputs);
    for (std::size_t k = 0; k < slots.size(); ++k) {
      Parameter p;
      p.name = var.name + "." + var.terms[t].name + "." + slots[k].name;
      p.value = *slots[k].value;
      p.kind = slots[k].kind;
      p.site = {owner, index, t, k};
      p.scale = std::isfinite(width) && width > 0 ? width : std::numeric_limits<double>::quiet_NaN();
      p.mf_parameter = slots[k].name != "height";
      const Bounds b = default_bounds(p.kind, p.value, var.minimum, var.maximum, fraction);
      p.lower = b.lower;
      p.upper = b.upper;
      round_bounds(p);
      out.push_back(std::move(p));
    }
  }
}

std::string number_text(double value) {
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  (void)error;
  return std::string(buffer, end);
}

// "; did you mean 'speed.*'?" for a glob whose first component is close to a variable's name.
std::string suggestion_for(std::string_view glob, const EngineModel& model) {
  const std::size_t dot = glob.find('.');
  const std::string_view head = glob.substr(0, dot);
  const std::string_view tail = dot == std::string_view::npos ? std::string_view() : glob.substr(dot);
  std::vector<std::string> names{"rule"};
  for (const auto& v : model.inputs) names.push_back(v.name);
  for (const auto& v : model.outputs) names.push_back(v.name);
  const std::string best = common::closest_name(head, names);
  if (best.empty() || best == head) return {};
  return "; did you mean '" + best + std::string(tail) + "'?";
}

}  // namespace

std::vector<Parameter> list_parameters(const EngineModel& model, double fraction) {
  std::vector<Parameter> out;
  const std::size_t inputs = model.inputs.size();
  for (std::size_t v = 0; v < model.inputs.size(); ++v)
    add_variable_parameters(out, model.inputs[v], ParameterSite::Owner::Input, v, inputs, fraction);
  for (std::size_t v = 0; v < model.outputs.size(); ++v)
    add_variable_parameters(out, model.outputs[v], ParameterSite::Owner::Output, v, inputs, fraction);
  std::size_t number = 0;
  for (std::size_t b = 0; b < model.rule_blocks.size(); ++b)
    for (std::size_t r = 0; r < model.rule_blocks[b].rules.size(); ++r) {
      Parameter p;
      p.name = "rule." + std::to_string(++number) + ".weight";
      p.value = model.rule_blocks[b].rules[r].weight;
      p.kind = ParameterKind::Weight;
      p.site = {ParameterSite::Owner::Rule, b, r, 0};
      p.scale = 1.0;
      p.mf_parameter = false;
      const Bounds bounds = default_bounds(p.kind, p.value, 0.0, 1.0, fraction);
      p.lower = bounds.lower;
      p.upper = bounds.upper;
      round_bounds(p);
      out.push_back(std::move(p));
    }
  return out;
}

std::string parameter_listing(std::span<const Parameter> parameters) {
  std::string text;
  for (const Parameter& p : parameters)
    text +=
        p.name + " " + number_text(p.value) + " " + number_text(p.lower) + " " + number_text(p.upper) + "\n";
  return text;
}

namespace {

double& parameter_ref(EngineModel& model, const ParameterSite& site) {
  switch (site.owner) {
    case ParameterSite::Owner::Input:
      return *slot_pointer(model.inputs[site.variable].terms[site.term].shape, site.slot);
    case ParameterSite::Owner::Output:
      return *slot_pointer(model.outputs[site.variable].terms[site.term].shape, site.slot);
    case ParameterSite::Owner::Rule:
      break;
  }
  return model.rule_blocks[site.variable].rules[site.term].weight;
}

}  // namespace

double read_parameter(const EngineModel& model, const ParameterSite& site) {
  return parameter_ref(const_cast<EngineModel&>(model), site);
}

void write_parameter(EngineModel& model, const ParameterSite& site, double value) {
  parameter_ref(model, site) = value;
}

bool glob_matches(std::string_view pattern, std::string_view name) {
  return ::fnmatch(std::string(pattern).c_str(), std::string(name).c_str(), 0) == 0;
}

// ---------------------------------------------------------------------------------------------
// The search space

ParameterSpace::ParameterSpace(const EngineModel& model, const SpaceOptions& options) : base_(model) {
  if (!(options.bounds_fraction > 0) || !std::isfinite(options.bounds_fraction))
    throw TuneError(true, "--bounds must be a fraction > 0 of each range width, got " +
                              number_text(options.bounds_fraction));
  for (const std::string& glob : options.free)
    if (glob.empty()) throw TuneError(true, "--free takes a glob such as 'speed.*', got an empty one");
  for (const std::string& glob : options.fix)
    if (glob.empty()) throw TuneError(true, "--fix takes a glob such as '*.height', got an empty one");

  parameters_ = list_parameters(model, options.bounds_fraction);
  const std::size_t n = parameters_.size();
  start_values_.resize(n);
  for (std::size_t i = 0; i < n; ++i) start_values_[i] = parameters_[i].value;

  // --free and --fix: each glob must name at least one parameter.
  const auto matching = [&](const std::string& glob, const char* flag) {
    std::vector<bool> hit(n, false);
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) any |= (hit[i] = glob_matches(glob, parameters_[i].name));
    if (!any)
      throw TuneError(false, std::string(flag) + " '" + glob + "' matches no parameter of the rulebase" +
                                 suggestion_for(glob, model) +
                                 " (names are VARIABLE.TERM.PARAMETER or rule.N.weight; --list-parameters "
                                 "lists them)");
    return hit;
  };
  free_.assign(n, options.free.empty());
  if (options.free.empty())
    for (std::size_t i = 0; i < n; ++i) free_[i] = parameters_[i].mf_parameter;
  for (const std::string& glob : options.free) {
    const std::vector<bool> hit = matching(glob, "--free");
    for (std::size_t i = 0; i < n; ++i) free_[i] = free_[i] || hit[i];
  }
  std::vector<bool> fixed_explicitly(n, false);
  for (const std::string& glob : options.fix) {
    const std::vector<bool> hit = matching(glob, "--fix");
    for (std::size_t i = 0; i < n; ++i) fixed_explicitly[i] = fixed_explicitly[i] || hit[i];
  }
  for (std::size_t i = 0; i < n; ++i) free_[i] = free_[i] && !fixed_explicitly[i];

  std::vector<double> lower(n), upper(n);
  for (std::size_t i = 0; i < n; ++i) {
    lower[i] = parameters_[i].lower;
    upper[i] = parameters_[i].upper;
  }

  // The mirror: each parameter's image, ties, mirror-invariant bounds.
  if (options.mirror) {
    MirrorTies ties = mirror_ties(model, parameters_, free_);
    mirror_ = std::move(ties.image);
    mirror_text_ = std::move(ties.description);
    warnings_ = std::move(ties.warnings);
    for (std::size_t i = 0; i < n; ++i) {
      const auto [j, sign] = mirror_[i];
      if (j == i && sign > 0) continue;
      if (j == i) {  // its own negative (a centred term's centre): pinned at 0, where the start has it
        free_[i] = false;
        continue;
      }
      // Free together: free if either is, unless --fix names either.
      const bool together = (free_[i] || free_[j]) && !fixed_explicitly[i] && !fixed_explicitly[j];
      free_[i] = free_[j] = together;
      if (sign > 0) {
        lower[i] = lower[j] = std::max(lower[i], lower[j]);
        upper[i] = upper[j] = std::min(upper[i], upper[j]);
      } else {
        const double lo = std::max(lower[i], -upper[j]), hi = std::min(upper[i], -lower[j]);
        lower[i] = lo;
        upper[i] = hi;
        lower[j] = -hi;
        upper[j] = -lo;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!free_[i] || !std::isfinite(start_values_[i])) {
      free_[i] = false;
      lower[i] = upper[i] = start_values_[i];
    }

  // Rounding: 6 significant decimals of the variable's range (of the value itself for slopes
  // and Linear coefficients).
  rounding_scale_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) rounding_scale_[i] = rounding_scale_of(parameters_[i]);

  // Order constraints, each as the start has it: within each term (with a gap, so that a
  // triangle or a ramp never collapses to a point), then across the terms of each variable by
  // their positions.
  std::vector<OrderConstraint> edges;
  {
    // The index of each term's first parameter (npos for a term without parameters).
    constexpr std::size_t npos = static_cast<std::size_t>(-1);
    std::vector<std::vector<std::size_t>> first_of_input(model.inputs.size()),
        first_of_output(model.outputs.size());
    for (std::size_t v = 0; v < model.inputs.size(); ++v)
      first_of_input[v].assign(model.inputs[v].terms.size(), npos);
    for (std::size_t v = 0; v < model.outputs.size(); ++v)
      first_of_output[v].assign(model.outputs[v].terms.size(), npos);
    for (std::size_t i = 0; i < n; ++i) {
      const ParameterSite& s = parameters_[i].site;
      if (s.slot != 0 || s.owner == ParameterSite::Owner::Rule) continue;
      (s.owner == ParameterSite::Owner::Input ? first_of_input : first_of_output)[s.variable][s.term] = i;
    }
    // An order as the start has it, each step at least kMinExtent of the range (or the start's
    // step, if smaller), a whole number of rounding steps.
    const auto add_chain_edge = [&](std::size_t a, std::size_t b) {
      const double va = start_values_[a], vb = start_values_[b];
      if (!std::isfinite(va) || !std::isfinite(vb)) return;
      if (vb < va) std::swap(a, b);
      double gap = std::min(std::fabs(vb - va), kMinExtent * parameters_[a].scale);
      if (!std::isfinite(gap)) gap = 0.0;
      if (rounding_scale_[a] > 0) gap = std::floor(gap * rounding_scale_[a]) / rounding_scale_[a];
      edges.push_back({a, b, gap});
    };
    const auto variable = [&](const auto& var, const std::vector<std::size_t>& term_first) {
      for (std::size_t t = 0; t < var.terms.size(); ++t) {
        if (term_first[t] == npos) continue;
        for (const auto& chain : layout_of(var.terms[t].shape).chains)
          for (std::size_t k = 1; k < chain.size(); ++k)
            add_chain_edge(term_first[t] + chain[k - 1], term_first[t] + chain[k]);
      }
      // Terms by position (the mean of the first and last position slots at the start).
      std::vector<std::pair<double, std::size_t>> positions;
      for (std::size_t t = 0; t < var.terms.size(); ++t)
        if (const auto p = layout_of(var.terms[t].shape).position; p && term_first[t] != npos) {
          const double key =
              0.5 * (start_values_[term_first[t] + p->first] + start_values_[term_first[t] + p->second]);
          if (std::isfinite(key)) positions.emplace_back(key, t);
        }
      std::stable_sort(positions.begin(), positions.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      for (std::size_t k = 1; k < positions.size(); ++k) {
        const std::size_t ta = positions[k - 1].second, tb = positions[k].second;
        const auto pa = *layout_of(var.terms[ta].shape).position,
                   pb = *layout_of(var.terms[tb].shape).position;
        const std::size_t a1 = term_first[ta] + pa.first, b1 = term_first[tb] + pb.first;
        const std::size_t a2 = term_first[ta] + pa.second, b2 = term_first[tb] + pb.second;
        // Only a strict order is kept (terms at the same place may pass each other), with the
        // same gap as a term's own steps: two terms never merge into one.
        if (start_values_[a1] < start_values_[b1]) add_chain_edge(a1, b1);
        if (start_values_[a2] < start_values_[b2]) add_chain_edge(a2, b2);
      }
    };
    for (std::size_t v = 0; v < model.inputs.size(); ++v) variable(model.inputs[v], first_of_input[v]);
    for (std::size_t v = 0; v < model.outputs.size(); ++v) variable(model.outputs[v], first_of_output[v]);
  }
  if (!mirror_.empty()) {  // closed under the mirror, so the constraint set is mirror-invariant
    const std::size_t count = edges.size();
    for (std::size_t e = 0; e < count; ++e) {
      const OrderConstraint c = edges[e];
      const auto [ia, sa] = mirror_[c.lower];
      const auto [ib, sb] = mirror_[c.upper];
      if (sa > 0 && sb > 0)
        edges.push_back({ia, ib, c.gap});
      else if (sa < 0 && sb < 0)
        edges.push_back({ib, ia, c.gap});
    }
  }
  // One constraint per pair, the largest gap.
  std::sort(edges.begin(), edges.end(), [](const OrderConstraint& x, const OrderConstraint& y) {
    return std::tie(x.lower, x.upper, y.gap) < std::tie(y.lower, y.upper, x.gap);
  });
  edges.erase(std::unique(edges.begin(), edges.end(),
                          [](const OrderConstraint& x, const OrderConstraint& y) {
                            return x.lower == y.lower && x.upper == y.upper;
                          }),
              edges.end());
  edges_ = edges;

  // Topological order (Kahn; every edge holds at the start with equal values only inside a
  // term's own chain, so the graph is acyclic).
  std::vector<std::vector<std::pair<std::size_t, double>>> successors(n), preds(n);
  std::vector<std::size_t> indegree(n, 0);
  for (const OrderConstraint& c : edges_) {
    successors[c.lower].emplace_back(c.upper, c.gap);
    preds[c.upper].emplace_back(c.lower, c.gap);
    ++indegree[c.upper];
  }
  std::vector<std::size_t> ready;
  for (std::size_t i = n; i-- > 0;)
    if (indegree[i] == 0) ready.push_back(i);
  while (!ready.empty()) {
    const std::size_t i = ready.back();
    ready.pop_back();
    order_.push_back(i);
    for (const auto& [j, gap] : successors[i])
      if (--indegree[j] == 0) ready.push_back(j);
  }
  if (order_.size() != n) throw TuneError(false, "the order constraints of the rulebase form a cycle");
  predecessor_start_.assign(1, 0);
  for (std::size_t i : order_) {
    predecessors_.insert(predecessors_.end(), preds[i].begin(), preds[i].end());
    predecessor_start_.push_back(predecessors_.size());
  }
  // Bounds along the constraints: lower forward, upper backward.
  for (std::size_t i : order_)
    for (const auto& [p, gap] : preds[i]) lower[i] = std::max(lower[i], lower[p] + gap);
  for (std::size_t k = order_.size(); k-- > 0;) {
    const std::size_t i = order_[k];
    for (const auto& [s, gap] : successors[i]) upper[i] = std::min(upper[i], upper[s] - gap);
  }
  for (std::size_t i = 0; i < n; ++i) {
    parameters_[i].lower = lower[i] + 0.0;  // + 0.0: no -0 from a mirrored bound
    parameters_[i].upper = upper[i] + 0.0;
    if (!(lower[i] < upper[i])) free_[i] = false;  // pinned by the constraints
  }

  // Coordinates: one per free parameter, a mirror pair sharing one.
  std::vector<bool> grouped(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (!free_[i] || grouped[i]) continue;
    Group g;
    g.members.push_back({i, 1.0});
    grouped[i] = true;
    if (!mirror_.empty()) {
      const auto [j, sign] = mirror_[i];
      if (j != i) {
        g.members.push_back({j, sign});
        grouped[j] = true;
      }
    }
    g.lower = lower[i];
    g.upper = upper[i];
    g.start = start_values_[i];
    groups_.push_back(std::move(g));
  }
  if (groups_.empty())
    throw TuneError(false,
                    "nothing to tune: no parameter is free (--free names parameters, --fix pins them; "
                    "--list-parameters lists them with their bounds)");
  for (const Group& g : groups_) start_unit_.push_back((g.start - g.lower) / (g.upper - g.lower));
}

std::size_t ParameterSpace::free_count() const {
  return static_cast<std::size_t>(std::count(free_.begin(), free_.end(), true));
}

const std::string& ParameterSpace::coordinate_name(std::size_t k) const {
  return parameters_[groups_[k].members.front().parameter].name;
}

void ParameterSpace::decode(std::span<const double> unit, std::span<double> values) const {
  const std::size_t n = parameters_.size();
  std::copy(start_values_.begin(), start_values_.end(), values.begin());
  for (std::size_t k = 0; k < groups_.size(); ++k) {
    const Group& g = groups_[k];
    const double u = std::clamp(std::isfinite(unit[k]) ? unit[k] : start_unit_[k], 0.0, 1.0);
    // Around the start, so that the start's coordinates give its values exactly.
    const double r = std::clamp(g.start + (u - start_unit_[k]) * (g.upper - g.lower), g.lower, g.upper);
    for (const Member& m : g.members) values[m.parameter] = m.sign * r;
  }
  const auto clamp_free = [&] {
    for (std::size_t i = 0; i < n; ++i)
      if (free_[i]) values[i] = std::clamp(values[i], parameters_[i].lower, parameters_[i].upper);
  };
  clamp_free();
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const std::size_t i = order_[k];
    for (std::size_t p = predecessor_start_[k]; p < predecessor_start_[k + 1]; ++p)
      values[i] = std::max(values[i], values[predecessors_[p].first] + predecessors_[p].second);
  }
  if (!mirror_.empty()) {
    thread_local std::vector<double> before;
    before.assign(values.begin(), values.end());
    for (std::size_t i = 0; i < n; ++i)
      if (free_[i]) values[i] = 0.5 * (before[i] + mirror_[i].second * before[mirror_[i].first]);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (free_[i] && rounding_scale_[i] > 0)
      values[i] = std::round(values[i] * rounding_scale_[i]) / rounding_scale_[i];
  clamp_free();
  for (std::size_t i = 0; i < n; ++i)
    if (free_[i]) values[i] += 0.0;  // -0 (a mirrored 0) is written as 0
}

std::vector<double> ParameterSpace::decode(std::span<const double> unit) const {
  std::vector<double> values(parameters_.size());
  decode(unit, values);
  return values;
}

std::vector<double> ParameterSpace::encode(std::span<const double> values) const {
  std::vector<double> unit(groups_.size());
  for (std::size_t k = 0; k < groups_.size(); ++k) {
    const Group& g = groups_[k];
    unit[k] = std::clamp(
        start_unit_[k] + (values[g.members.front().parameter] - g.start) / (g.upper - g.lower), 0.0, 1.0);
  }
  return unit;
}

void ParameterSpace::apply(std::span<const double> values, EngineModel& model) const {
  for (std::size_t i = 0; i < parameters_.size(); ++i)
    if (free_[i]) write_parameter(model, parameters_[i].site, values[i]);
}

EngineModel ParameterSpace::model_for(std::span<const double> values) const {
  EngineModel model = base_;
  apply(values, model);
  return model;
}

std::optional<std::string> ParameterSpace::violation(std::span<const double> values) const {
  const std::size_t n = parameters_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Parameter& p = parameters_[i];
    if (!free_[i]) {
      if (!(values[i] == start_values_[i]) && std::isfinite(start_values_[i]))
        return p.name + " is fixed at " + number_text(start_values_[i]) + " but is " + number_text(values[i]);
      continue;
    }
    if (!(values[i] >= p.lower && values[i] <= p.upper))
      return p.name + " = " + number_text(values[i]) + " is outside [" + number_text(p.lower) + ", " +
             number_text(p.upper) + "]";
    if (p.kind == ParameterKind::Width && !(values[i] > 0)) return p.name + " is not positive";
  }
  for (const OrderConstraint& c : edges_) {
    // The gap, less what rounding may take from it (two steps) and float noise.
    const double step = rounding_scale_[c.lower] > 0 ? 1.0 / rounding_scale_[c.lower] : 0.0;
    const double slack = c.gap > 0 ? 2 * step + 1e-12 * std::fabs(values[c.upper]) : 0.0;
    if (!(values[c.upper] - values[c.lower] >= c.gap - slack))
      return parameters_[c.lower].name + " = " + number_text(values[c.lower]) + " and " +
             parameters_[c.upper].name + " = " + number_text(values[c.upper]) +
             " are not in order (at least " + number_text(c.gap) + " apart)";
    if (c.gap > 0 && !(values[c.upper] > values[c.lower]))
      return parameters_[c.lower].name + " and " + parameters_[c.upper].name + " collapsed to one point";
  }
  if (!mirror_.empty())
    for (std::size_t i = 0; i < n; ++i) {
      const auto [j, sign] = mirror_[i];
      if (!(values[j] == sign * values[i]))
        return parameters_[j].name + " = " + number_text(values[j]) + " is not the mirror image (" +
               number_text(sign * values[i]) + ") of " + parameters_[i].name;
    }
  return std::nullopt;
}

}  // namespace fuzzynav::tune
