// SPDX-License-Identifier: GPL-3.0-or-later
#include "fuzzy_engine/names.hpp"

#include <array>
#include <variant>

namespace fuzzynav::fuzzy {
namespace {
using namespace std::string_view_literals;

constexpr std::array<std::pair<std::string_view, TNorm>, 7> kTNorms{{
    {"Minimum"sv, TNorm::Minimum},
    {"AlgebraicProduct"sv, TNorm::AlgebraicProduct},
    {"BoundedDifference"sv, TNorm::BoundedDifference},
    {"DrasticProduct"sv, TNorm::DrasticProduct},
    {"EinsteinProduct"sv, TNorm::EinsteinProduct},
    {"HamacherProduct"sv, TNorm::HamacherProduct},
    {"NilpotentMinimum"sv, TNorm::NilpotentMinimum},
}};
constexpr std::array<std::pair<std::string_view, SNorm>, 9> kSNorms{{
    {"Maximum"sv, SNorm::Maximum},
    {"AlgebraicSum"sv, SNorm::AlgebraicSum},
    {"BoundedSum"sv, SNorm::BoundedSum},
    {"DrasticSum"sv, SNorm::DrasticSum},
    {"EinsteinSum"sv, SNorm::EinsteinSum},
    {"HamacherSum"sv, SNorm::HamacherSum},
    {"NilpotentMaximum"sv, SNorm::NilpotentMaximum},
    {"NormalizedSum"sv, SNorm::NormalizedSum},
    {"UnboundedSum"sv, SNorm::UnboundedSum},
}};
constexpr std::array<std::pair<std::string_view, Hedge>, 6> kHedges{{
    {"not"sv, Hedge::Not},
    {"very"sv, Hedge::Very},
    {"somewhat"sv, Hedge::Somewhat},
    {"extremely"sv, Hedge::Extremely},
    {"seldom"sv, Hedge::Seldom},
    {"any"sv, Hedge::Any},
}};
constexpr std::array<std::pair<std::string_view, ActivationKind>, 7> kActivations{{
    {"General"sv, ActivationKind::General},
    {"First"sv, ActivationKind::First},
    {"Last"sv, ActivationKind::Last},
    {"Highest"sv, ActivationKind::Highest},
    {"Lowest"sv, ActivationKind::Lowest},
    {"Proportional"sv, ActivationKind::Proportional},
    {"Threshold"sv, ActivationKind::Threshold},
}};
constexpr std::array<std::pair<std::string_view, DefuzzifierKind>, 7> kDefuzzifiers{{
    {"Centroid"sv, DefuzzifierKind::Centroid},
    {"Bisector"sv, DefuzzifierKind::Bisector},
    {"LargestOfMaximum"sv, DefuzzifierKind::LargestOfMaximum},
    {"MeanOfMaximum"sv, DefuzzifierKind::MeanOfMaximum},
    {"SmallestOfMaximum"sv, DefuzzifierKind::SmallestOfMaximum},
    {"WeightedAverage"sv, DefuzzifierKind::WeightedAverage},
    {"WeightedSum"sv, DefuzzifierKind::WeightedSum},
}};
constexpr std::array<std::pair<std::string_view, WeightedType>, 3> kWeightedTypes{{
    {"Automatic"sv, WeightedType::Automatic},
    {"TakagiSugeno"sv, WeightedType::TakagiSugeno},
    {"Tsukamoto"sv, WeightedType::Tsukamoto},
}};
constexpr std::array<std::pair<std::string_view, Comparison>, 6> kComparisons{{
    {"<"sv, Comparison::LessThan},
    {"<="sv, Comparison::LessThanOrEqualTo},
    {"=="sv, Comparison::EqualTo},
    {"!="sv, Comparison::NotEqualTo},
    {">="sv, Comparison::GreaterThanOrEqualTo},
    {">"sv, Comparison::GreaterThan},
}};
// In TermShape's alternative order.
constexpr std::array<std::string_view, std::variant_size_v<TermShape>> kTermTypes{
    "Bell"sv,           "Binary"sv,
    "Concave"sv,        "Constant"sv,
    "Cosine"sv,         "Discrete"sv,
    "Gaussian"sv,       "GaussianProduct"sv,
    "Linear"sv,         "PiShape"sv,
    "Ramp"sv,           "Rectangle"sv,
    "Sigmoid"sv,        "SigmoidDifference"sv,
    "SigmoidProduct"sv, "Spike"sv,
    "SShape"sv,         "Trapezoid"sv,
    "Triangle"sv,       "ZShape"sv,
    "Function"sv};

template <typename Enum, std::size_t N>
std::string_view lookup(const std::array<std::pair<std::string_view, Enum>, N>& table, Enum value) {
  for (const auto& [text, entry] : table)
    if (entry == value) return text;
  return "?";
}
}  // namespace

NameTable<TNorm> tnorm_names() { return kTNorms; }
NameTable<SNorm> snorm_names() { return kSNorms; }
NameTable<Hedge> hedge_names() { return kHedges; }
NameTable<ActivationKind> activation_names() { return kActivations; }
NameTable<DefuzzifierKind> defuzzifier_names() { return kDefuzzifiers; }
NameTable<WeightedType> weighted_type_names() { return kWeightedTypes; }
NameTable<Comparison> comparison_names() { return kComparisons; }

std::string_view name_of(TNorm value) { return lookup(kTNorms, value); }
std::string_view name_of(SNorm value) { return lookup(kSNorms, value); }
std::string_view name_of(Hedge value) { return lookup(kHedges, value); }
std::string_view name_of(ActivationKind value) { return lookup(kActivations, value); }
std::string_view name_of(DefuzzifierKind value) { return lookup(kDefuzzifiers, value); }
std::string_view name_of(WeightedType value) { return lookup(kWeightedTypes, value); }
std::string_view name_of(Comparison value) { return lookup(kComparisons, value); }

std::span<const std::string_view> term_type_names() { return kTermTypes; }
std::string_view term_type_name(const TermShape& shape) { return kTermTypes[shape.index()]; }

}  // namespace fuzzynav::fuzzy
