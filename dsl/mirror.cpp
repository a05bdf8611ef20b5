// SPDX-License-Identifier: GPL-3.0-or-later
#include "dsl/mirror.hpp"

#include <nlohmann/json.hpp>

#include <utility>
#include <vector>

namespace fuzzynav::dsl {

std::optional<fuzzy::MirrorMap> declared_mirror(const fuzzy::EngineModel& model, std::string& error) {
  error.clear();
  if (model.properties_json.empty()) return std::nullopt;
  const nlohmann::json properties = nlohmann::json::parse(model.properties_json, nullptr, false);
  if (properties.is_discarded()) {
    error = "properties: not valid JSON";
    return std::nullopt;
  }
  if (!properties.is_object() || !properties.contains("mirror")) return std::nullopt;
  const nlohmann::json& mirror = properties["mirror"];
  if (!mirror.is_object()) {
    error = "properties.mirror: expected an object {\"variable\": \"[-]image\", ...}";
    return std::nullopt;
  }
  std::vector<std::pair<std::string, std::string>> entries;
  for (const auto& [name, image] : mirror.items()) {
    if (!image.is_string()) {
      error = "properties.mirror." + name + ": expected a string \"[-]variable\"";
      return std::nullopt;
    }
    entries.emplace_back(name, image.get<std::string>());
  }
  auto map = fuzzy::make_mirror_map(model, entries, error);
  if (!map) error = "properties." + error;
  return map;
}

std::string describe_mirror(const fuzzy::EngineModel& model, const fuzzy::MirrorMap& mirror) {
  std::string text;
  const auto add = [&](const auto& variables, const std::vector<fuzzy::MirrorMap::Entry>& map) {
    for (std::size_t v = 0; v < map.size(); ++v) {
      const std::size_t t = map[v].target;
      const bool negated = map[v].sign < 0;
      if (t == v && !negated) continue;
      const bool swap = t != v && map[t].target == v && map[t].sign == map[v].sign;
      if (swap && t < v) continue;  // a swap is written once, at its first variable
      text += (text.empty() ? "" : ", ") + variables[v].name + (swap ? " <-> " : " -> ") +
              (negated ? "-" : "") + variables[t].name;
    }
  };
  add(model.inputs, mirror.inputs);
  add(model.outputs, mirror.outputs);
  return text.empty() ? "identity" : text;
}

}  // namespace fuzzynav::dsl
