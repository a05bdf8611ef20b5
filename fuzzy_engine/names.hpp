// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzylite 6's names for the model's enumerations and term types (as FLL spells them).
// One table per enumeration, used by the parsers' keyword tables, the writers and messages.
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <utility>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy {

template <typename Enum>
using NameTable = std::span<const std::pair<std::string_view, Enum>>;

NameTable<TNorm> tnorm_names();
NameTable<SNorm> snorm_names();
NameTable<Hedge> hedge_names();  // "not", "very", "somewhat", "extremely", "seldom", "any"
NameTable<ActivationKind> activation_names();
NameTable<DefuzzifierKind> defuzzifier_names();
NameTable<WeightedType> weighted_type_names();
NameTable<Comparison> comparison_names();  // "<", "<=", "==", "!=", ">=", ">"

std::string_view name_of(TNorm value);
std::string_view name_of(SNorm value);
std::string_view name_of(Hedge value);
std::string_view name_of(ActivationKind value);
std::string_view name_of(DefuzzifierKind value);
std::string_view name_of(WeightedType value);
std::string_view name_of(Comparison value);

template <typename Enum>
std::optional<Enum> find_name(NameTable<Enum> table, std::string_view name) {
  for (const auto& [text, value] : table)
    if (text == name) return value;
  return std::nullopt;
}

// Term types: "Bell", "Binary", ... in TermShape's alternative order.
std::span<const std::string_view> term_type_names();
std::string_view term_type_name(const TermShape& shape);

}  // namespace fuzzynav::fuzzy
