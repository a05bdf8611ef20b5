// SPDX-License-Identifier: GPL-3.0-or-later
#include "dsl/detail/fis_mapping.hpp"

#include <array>
#include <utility>

#include "fuzzy_engine/names.hpp"

namespace fuzzynav::dsl::detail {
namespace {
using namespace std::string_view_literals;

// MATLAB's parameter orders (its documentation of each *mf function) against fuzzylite's.
const std::vector<FisMembership>& table() {
  static const std::vector<FisMembership> memberships{
      {"trimf", "Triangle", {0, 1, 2}, "a b c"},
      {"trapmf", "Trapezoid", {0, 1, 2, 3}, "a b c d"},
      {"gaussmf", "Gaussian", {1, 0}, "sigma c"},
      {"gauss2mf", "GaussianProduct", {1, 0, 3, 2}, "sigma1 c1 sigma2 c2"},
      {"gbellmf", "Bell", {2, 0, 1}, "a b c"},
      {"sigmf", "Sigmoid", {1, 0}, "a c"},
      {"dsigmf", "SigmoidDifference", {1, 0, 2, 3}, "a1 c1 a2 c2"},
      {"psigmf", "SigmoidProduct", {1, 0, 2, 3}, "a1 c1 a2 c2"},
      {"smf", "SShape", {0, 1}, "a b"},
      {"zmf", "ZShape", {0, 1}, "a b"},
      {"pimf", "PiShape", {0, 1, 2, 3}, "a b c d"},
      {"constant", "Constant", {0}, "c"},
      {"linear", "Linear", {}, "a1 ... an c"},
      // fuzzylite's names (FisImporter), in fuzzylite's parameter order.
      {"binarymf", "Binary", {0, 1}, "start direction", true},
      {"concavemf", "Concave", {0, 1}, "inflection end", true},
      {"cosinemf", "Cosine", {0, 1}, "center width", true},
      {"discretemf", "Discrete", {}, "x1 y1 x2 y2 ...", true},
      {"rampmf", "Ramp", {0, 1}, "start end", true},
      {"rectmf", "Rectangle", {0, 1}, "start end", true},
      {"spikemf", "Spike", {0, 1}, "center width", true},
      {"function", "Function", {}, "formula", true},
  };
  return memberships;
}

// Both MATLAB's names and those of Octave's fuzzy-logic-toolkit 0.4.6 (eval_firing_strength.m).
constexpr std::array<std::pair<std::string_view, std::string_view>, 7> kTNorms{{
    {"min"sv, "Minimum"sv},
    {"prod"sv, "AlgebraicProduct"sv},
    {"algebraic_product"sv, "AlgebraicProduct"sv},
    {"bounded_difference"sv, "BoundedDifference"sv},
    {"drastic_product"sv, "DrasticProduct"sv},
    {"einstein_product"sv, "EinsteinProduct"sv},
    {"hamacher_product"sv, "HamacherProduct"sv},
}};
constexpr std::array<std::pair<std::string_view, std::string_view>, 8> kSNorms{{
    {"max"sv, "Maximum"sv},
    {"probor"sv, "AlgebraicSum"sv},
    {"algebraic_sum"sv, "AlgebraicSum"sv},
    {"sum"sv, "UnboundedSum"sv},
    {"bounded_sum"sv, "BoundedSum"sv},
    {"drastic_sum"sv, "DrasticSum"sv},
    {"einstein_sum"sv, "EinsteinSum"sv},
    {"hamacher_sum"sv, "HamacherSum"sv},
}};
constexpr std::array<std::pair<std::string_view, std::string_view>, 7> kDefuzzifiers{{
    {"centroid"sv, "Centroid"sv},
    {"bisector"sv, "Bisector"sv},
    {"mom"sv, "MeanOfMaximum"sv},
    {"som"sv, "SmallestOfMaximum"sv},
    {"lom"sv, "LargestOfMaximum"sv},
    {"wtaver"sv, "WeightedAverage"sv},
    {"wtsum"sv, "WeightedSum"sv},
}};

template <std::size_t N>
std::optional<std::string_view> lookup(
    const std::array<std::pair<std::string_view, std::string_view>, N>& table, std::string_view key) {
  for (const auto& [fis, fll] : table)
    if (fis == key) return fll;
  return std::nullopt;
}
// The first .fis name of a model name (MATLAB's names come first in the tables).
template <std::size_t N>
std::optional<std::string_view> reverse(
    const std::array<std::pair<std::string_view, std::string_view>, N>& table, std::string_view fll) {
  for (const auto& [fis, name] : table)
    if (name == fll) return fis;
  return std::nullopt;
}
}  // namespace

std::span<const FisMembership> fis_memberships() { return table(); }

const FisMembership* fis_membership(std::string_view fis_name) {
  for (const FisMembership& m : table())
    if (m.fis == fis_name) return &m;
  return nullptr;
}
const FisMembership* fis_membership_for(std::string_view fll_type) {
  for (const FisMembership& m : table())
    if (m.fll == fll_type && !m.fuzzylite_only) return &m;
  return nullptr;
}

using namespace std::string_view_literals;

// fuzzylite's FisImporter also reads these (never written: MATLAB and Octave lack them).
constexpr std::array<std::pair<std::string_view, std::string_view>, 1> kFuzzyliteTNorms{{
    {"nilpotent_minimum"sv, "NilpotentMinimum"sv},
}};
constexpr std::array<std::pair<std::string_view, std::string_view>, 2> kFuzzyliteSNorms{{
    {"normalized_sum"sv, "NormalizedSum"sv},
    {"nilpotent_maximum"sv, "NilpotentMaximum"sv},
}};

std::optional<std::string_view> fis_tnorm(std::string_view name) {
  if (auto mapped = lookup(kTNorms, name)) return mapped;
  return lookup(kFuzzyliteTNorms, name);
}
std::optional<std::string_view> fis_snorm(std::string_view name) {
  if (auto mapped = lookup(kSNorms, name)) return mapped;
  return lookup(kFuzzyliteSNorms, name);
}
std::optional<std::string_view> fis_defuzzifier(std::string_view name) { return lookup(kDefuzzifiers, name); }
std::vector<std::string_view> fis_tnorm_names() {
  std::vector<std::string_view> names;
  for (const auto& entry : kTNorms) names.push_back(entry.first);
  return names;
}
std::vector<std::string_view> fis_snorm_names() {
  std::vector<std::string_view> names;
  for (const auto& entry : kSNorms) names.push_back(entry.first);
  return names;
}

std::optional<std::string_view> fis_name_of(fuzzy::TNorm norm) {
  return reverse(kTNorms, fuzzy::name_of(norm));
}
std::optional<std::string_view> fis_name_of(fuzzy::SNorm norm) {
  return reverse(kSNorms, fuzzy::name_of(norm));
}
std::string_view fis_name_of(fuzzy::DefuzzifierKind kind) {
  return *reverse(kDefuzzifiers, fuzzy::name_of(kind));
}

}  // namespace fuzzynav::dsl::detail
