// SPDX-License-Identifier: GPL-3.0-or-later
// How .fis names map onto the model's (fuzzylite's) names: membership functions with their
// parameter order, and the And/Or/Imp/Agg/Defuzz methods of MATLAB and of Octave's
// fuzzy-logic-toolkit 0.4.6. Shared by the .fis reader and writer; docs/rulebase-fis.md has the
// tables.
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::dsl::detail {

// MATLAB/Octave evaluate a Mamdani output on this many points (evalfis's num_points default).
inline constexpr int kMatlabPoints = 101;

struct FisMembership {
  std::string_view fis;            // "gaussmf"
  std::string_view fll;            // "Gaussian"
  std::vector<std::size_t> order;  // order[k]: the .fis parameter that is FLL parameter k
  std::string_view signature;      // "sigma c"
  // fuzzylite's own extensions (its FisExporter writes them: binarymf, concavemf, cosinemf,
  // discretemf, rampmf, rectmf, spikemf, function): read, never written (MATLAB and Octave
  // do not know them).
  bool fuzzylite_only = false;
};

std::span<const FisMembership> fis_memberships();
const FisMembership* fis_membership(std::string_view fis_name);
const FisMembership* fis_membership_for(std::string_view fll_type);

std::optional<std::string_view> fis_tnorm(std::string_view fis_name);  // -> "Minimum", ...
std::optional<std::string_view> fis_snorm(std::string_view fis_name);  // -> "Maximum", ...
std::optional<std::string_view> fis_defuzzifier(std::string_view fis_name);
std::vector<std::string_view> fis_tnorm_names();
std::vector<std::string_view> fis_snorm_names();

// The .fis names the writer uses (MATLAB's where MATLAB has one); nullopt: no .fis name.
std::optional<std::string_view> fis_name_of(fuzzy::TNorm norm);
std::optional<std::string_view> fis_name_of(fuzzy::SNorm norm);
std::string_view fis_name_of(fuzzy::DefuzzifierKind kind);

}  // namespace fuzzynav::dsl::detail
