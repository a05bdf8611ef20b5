// SPDX-License-Identifier: GPL-3.0-or-later
// Mirror ties (`fuzzynav tune --mirror`): the mirror map of a rulebase (properties.mirror,
// docs/rulebase-json.md) extended from variables to parameters. A term's image is the term of
// the image variable with the mirrored membership function (as coverage's symmetry check
// defines it); each parameter of the term then equals +- a parameter of its image: for
// course -> -course, LEFT.mean == -RIGHT.mean and LEFT.standard_deviation ==
// RIGHT.standard_deviation; a triangle (a, b, c) mirrors to (-c, -b, -a); an SShape to a ZShape.
// Rule weights are tied to the weights of the image rules.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "fuzzy_engine/coverage.hpp"
#include "fuzzy_engine/model.hpp"
#include "tune/parameters.hpp"

namespace fuzzynav::tune {

struct MirrorTies {
  // For each parameter (list_parameters order): its image's index and sign (image value ==
  // sign * value). A parameter that maps to itself with sign 1 is its own image.
  std::vector<std::pair<std::size_t, double>> image;
  std::string description;  // "course -> -course, proximityRgt <-> proximityLft, yawrate -> -yawrate"
  // Rules without a mirror image in the start: the tuned rulebase keeps that asymmetry.
  std::vector<std::string> warnings;
};

// Throws TuneError when the rulebase has no (valid) mirror map, or a term without a mirror
// image (its parameters could not be tied). Rules without an image are a warning: the tuned
// rulebase is then exactly as asymmetric as the start, in those rules only.
// `free` says which parameters may move: rule images are only looked up for free weights.
MirrorTies mirror_ties(const fuzzy::EngineModel& model, std::span<const Parameter> parameters,
                       const std::vector<bool>& free);

}  // namespace fuzzynav::tune
