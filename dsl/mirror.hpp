// SPDX-License-Identifier: GPL-3.0-or-later
// The mirror map a rulebase declares in its properties (`"properties": {"mirror": {"course":
// "-course", "proximityRgt": "proximityLft", ...}}` in JSON, a `#@properties:` line in FLL;
// docs/rulebase-json.md), read in one place for every command that uses it: coverage's symmetry
// check (`validate --coverage`) and the tuner's mirror ties (`tune --mirror`).
#pragma once

#include <optional>
#include <string>

#include "fuzzy_engine/coverage.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::dsl {

// The declared map. nullopt with an empty `error` when the rulebase declares none: no
// properties, properties that are not a JSON object (they may serve other tools), or no
// "mirror" member. nullopt with `error` set ("properties...: ...") when the properties are not
// JSON, "mirror" is not an object of strings, or the map is not a valid mirror of the model.
std::optional<fuzzy::MirrorMap> declared_mirror(const fuzzy::EngineModel& model, std::string& error);

// The map as people write it, e.g. "course -> -course, proximityRgt <-> proximityLft"; a
// variable mapped to itself is left out; "identity" when every variable is.
std::string describe_mirror(const fuzzy::EngineModel& model, const fuzzy::MirrorMap& mirror);

}  // namespace fuzzynav::dsl
