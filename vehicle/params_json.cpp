// SPDX-License-Identifier: GPL-3.0-or-later
#include "vehicle/params_json.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "common/detail/json.hpp"
#include "common/json.hpp"
#include "common/limits.hpp"
#include "common/text_file.hpp"

namespace fuzzynav::vehicle {
namespace {

using nlohmann::json;

enum class Dimension {
  length,
  mass,
  time,
  velocity,
  acceleration,
  inertia,
  force,
  torque,
  drag,
  ratio,
  per_percent,
  per_degree
};

struct Unit {
  std::string_view name;
  double to_si;  // multiply a value in this unit by to_si to get the program's unit
};

// Accepted units per dimension; the first one is what params_to_json writes.
const std::vector<Unit>& units_of(Dimension d) {
  static const std::map<Dimension, std::vector<Unit>> table = {
      {Dimension::length, {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}}},
      {Dimension::mass, {{"kg", 1.0}, {"g", 0.001}}},
      {Dimension::time, {{"s", 1.0}, {"ms", 0.001}}},
      {Dimension::velocity, {{"m/s", 1.0}}},
      {Dimension::acceleration, {{"m/s^2", 1.0}}},
      {Dimension::inertia, {{"kg m^2", 1.0}}},
      {Dimension::force, {{"N", 1.0}}},
      {Dimension::torque, {{"N m", 1.0}, {"N cm", 0.01}, {"N mm", 0.001}}},
      {Dimension::drag, {{"N s^2/m^2", 1.0}}},
      {Dimension::ratio, {{"1", 1.0}}},
      // Magic-formula B: the program keeps B per percent of slip ratio and per degree of slip
      // angle (Table A1's reading); B per unit slip or per radian is converted.
      {Dimension::per_percent, {{"1/%", 1.0}, {"1", 0.01}}},
      {Dimension::per_degree, {{"1/deg", 1.0}, {"1/rad", std::numbers::pi / 180.0}}},
  };
  return table.at(d);
}

struct Field {
  std::string path;  // JSON pointer
  Dimension dimension;
  std::function<double&(Params&)> member;
};

void add_formula(std::vector<Field>& fields, const std::string& path, Dimension b_unit, Dimension d_unit,
                 MagicFormula Params::*formula) {
  fields.push_back({path + "/B", b_unit, [formula](Params& p) -> double& { return (p.*formula).B; }});
  fields.push_back(
      {path + "/C", Dimension::ratio, [formula](Params& p) -> double& { return (p.*formula).C; }});
  fields.push_back({path + "/D", d_unit, [formula](Params& p) -> double& { return (p.*formula).D; }});
  fields.push_back(
      {path + "/E", Dimension::ratio, [formula](Params& p) -> double& { return (p.*formula).E; }});
}

const std::vector<Field>& fields() {
  static const std::vector<Field> table = [] {
    std::vector<Field> f;
    auto add = [&f](std::string path, Dimension d, double Params::*member) {
      f.push_back({std::move(path), d, [member](Params& p) -> double& { return p.*member; }});
    };
    add("/geometry/wheel_radius", Dimension::length, &Params::wheel_radius);
    add("/geometry/track", Dimension::length, &Params::track);
    add("/geometry/axle_offset", Dimension::length, &Params::axle_offset);
    add("/geometry/front_caster_distance", Dimension::length, &Params::front_caster_distance);
    add("/geometry/rear_caster_distance", Dimension::length, &Params::rear_caster_distance);
    add("/geometry/caster_trail", Dimension::length, &Params::caster_trail);
    add("/geometry/mass_centre_height", Dimension::length, &Params::mass_centre_height);
    f.push_back({"/geometry/footprint/front", Dimension::length,
                 [](Params& p) -> double& { return p.footprint.front; }});
    f.push_back({"/geometry/footprint/rear", Dimension::length,
                 [](Params& p) -> double& { return p.footprint.rear; }});
    f.push_back({"/geometry/footprint/half_width", Dimension::length,
                 [](Params& p) -> double& { return p.footprint.half_width; }});
    add("/inertia/mass", Dimension::mass, &Params::mass);
    add("/inertia/yaw_inertia", Dimension::inertia, &Params::yaw_inertia);
    add("/inertia/wheel_inertia", Dimension::inertia, &Params::wheel_inertia);
    add("/inertia/gravity", Dimension::acceleration, &Params::gravity);
    add("/resistance/drag_x", Dimension::drag, &Params::drag_x);
    add("/resistance/drag_y", Dimension::drag, &Params::drag_y);
    add("/resistance/rolling_resistance", Dimension::ratio, &Params::rolling_resistance);
    add("/load/powered_axle_share", Dimension::ratio, &Params::powered_axle_load_share);
    add_formula(f, "/tire/longitudinal", Dimension::per_percent, Dimension::force, &Params::longitudinal);
    add_formula(f, "/tire/lateral", Dimension::per_degree, Dimension::force, &Params::lateral);
    add_formula(f, "/tire/aligning", Dimension::per_degree, Dimension::torque, &Params::aligning);
    add("/tire/nominal_friction", Dimension::ratio, &Params::nominal_friction);
    add("/tire/nominal_load", Dimension::force, &Params::nominal_load);
    add("/tire/slip_velocity_floor", Dimension::velocity, &Params::slip_velocity_floor);
    add("/drive/servo_time_constant", Dimension::time, &Params::servo_time_constant);
    add("/drive/motor_torque_limit", Dimension::torque, &Params::motor_torque_limit);
    add("/impact/body_friction", Dimension::ratio, &Params::body_friction);
    add("/impact/restitution", Dimension::ratio, &Params::restitution);
    add("/impact/restitution_velocity_threshold", Dimension::velocity,
        &Params::restitution_velocity_threshold);
    add("/impact/penetration_tolerance", Dimension::length, &Params::penetration_tolerance);
    add("/integration/time_step", Dimension::time, &Params::time_step);
    return f;
  }();
  return table;
}

constexpr std::string_view kIntegratorPath = "/integration/integrator";
// Free-text keys allowed anywhere an object is expected (documentation in the file).
bool is_comment_key(const std::string& key) { return key == "note" || key == "source"; }

std::string units_list(Dimension d) {
  std::string out;
  for (const Unit& u : units_of(d)) out += (out.empty() ? "'" : ", '") + std::string(u.name) + "'";
  return out;
}

class Loader {
 public:
  Loader(std::string_view text, const std::string& file, std::vector<common::Diagnostic>& out)
      : text_(text), positions_(text), file_(file), out_(out) {}

  // An error at `path`: at its value, or its member name (`at_name`, e.g. an unknown key), or,
  // for a value that is missing, at the closest enclosing object that is there.
  void error(const std::string& path, const std::string& message, bool at_name = false) {
    out_.push_back(common::diagnostic_at(text_, file_, positions_.nearest_offset(path, at_name), message,
                                         path.empty() ? "/" : path));
  }

  // An impossible value of the field at `path`: at its number ({"value": X}) when written.
  void value_error(const std::string& path, const std::string& message) {
    const auto number = positions_.value_offset(path + "/value");
    out_.push_back(common::diagnostic_at(text_, file_, number ? *number : positions_.nearest_offset(path),
                                         message, path.empty() ? "/" : path));
  }

  // Reports every key of `node` (an object at `path`) that is not in `known`.
  void check_keys(const json& node, const std::string& path, const std::set<std::string>& known) {
    for (const auto& [key, value] : node.items()) {
      if (known.count(key) || is_comment_key(key)) continue;
      std::vector<std::string> candidates(known.begin(), known.end());
      const std::string suggestion = common::closest_name(key, candidates);
      error(common::json_pointer_join(path, key),
            "unknown key '" + key + "'" +
                (suggestion.empty() ? std::string() : "; did you mean '" + suggestion + "'?"),
            true);
    }
  }

  void load(const json& root, Params& params) {
    if (!root.is_object()) {
      error("", "the vehicle file must be a JSON object");
      return;
    }
    // The tree of groups the fields imply, to check keys at every level.
    std::map<std::string, std::set<std::string>> children;
    auto register_path = [&children](const std::string& path) {
      std::size_t start = 0;
      while (true) {
        const std::size_t slash = path.find('/', start + 1);
        const std::string parent = path.substr(0, start);
        const std::string child =
            path.substr(start + 1, slash == std::string::npos ? std::string::npos : slash - start - 1);
        children[parent].insert(child);
        if (slash == std::string::npos) break;
        start = slash;
      }
    };
    for (const Field& f : fields()) register_path(f.path);
    register_path(std::string(kIntegratorPath));
    children[""].insert("name");

    for (const auto& [group, keys] : children) {
      const json* node = find(root, group);
      if (node == nullptr) continue;  // reported as missing by the field below
      if (!node->is_object()) {
        error(group, "must be an object");
        continue;
      }
      check_keys(*node, group, keys);
    }
    if (root.contains("name") && !root["name"].is_string()) error("/name", "must be a string");

    for (const Field& f : fields()) read_value(root, f, params);

    const json* integrator = find(root, std::string(kIntegratorPath));
    if (integrator == nullptr) {
      error(std::string(kIntegratorPath), "missing (\"rk4\" or \"semi-implicit-euler\")");
    } else if (!integrator->is_string() ||
               !parse_integrator(integrator->get<std::string>(), params.integrator)) {
      error(std::string(kIntegratorPath),
            "must be \"rk4\" or \"semi-implicit-euler\", got " + integrator->dump());
    }
  }

 private:
  // The node at a JSON pointer, or nullptr if some part is missing (or not an object).
  static const json* find(const json& root, const std::string& path) {
    const json* node = &root;
    std::size_t start = 0;
    while (start < path.size()) {
      const std::size_t slash = path.find('/', start + 1);
      const std::string key =
          path.substr(start + 1, slash == std::string::npos ? std::string::npos : slash - start - 1);
      if (!node->is_object() || !node->contains(key)) return nullptr;
      node = &(*node)[key];
      if (slash == std::string::npos) break;
      start = slash;
    }
    return node;
  }

  void read_value(const json& root, const Field& f, Params& params) {
    const json* node = find(root, f.path);
    if (node == nullptr) {
      error(f.path,
            "missing value (expected {\"value\": NUMBER, \"unit\": " + units_list(f.dimension) + "})");
      return;
    }
    if (!node->is_object()) {
      error(f.path, "must be {\"value\": NUMBER, \"unit\": UNIT}, got " + node->dump());
      return;
    }
    for (const auto& [key, value] : node->items()) {
      if (key != "value" && key != "unit" && !is_comment_key(key))
        error(common::json_pointer_join(f.path, key), "unknown key '" + key + "'", true);
    }
    if (!node->contains("value") || !(*node)["value"].is_number()) {
      error(f.path + "/value", "missing or not a number");
      return;
    }
    if (!node->contains("unit") || !(*node)["unit"].is_string()) {
      error(f.path + "/unit", "missing unit (one of " + units_list(f.dimension) + ")");
      return;
    }
    const std::string unit = (*node)["unit"].get<std::string>();
    for (const Unit& u : units_of(f.dimension)) {
      if (u.name == unit) {
        f.member(params) = (*node)["value"].get<double>() * u.to_si;
        return;
      }
    }
    error(f.path + "/unit",
          "unit '" + unit + "' does not fit this value; expected one of " + units_list(f.dimension));
  }

  std::string_view text_;
  common::JsonIndex positions_;
  const std::string& file_;
  std::vector<common::Diagnostic>& out_;
};

}  // namespace

ParamsLoad parse_params(std::string_view text, const std::string& file_name) {
  ParamsLoad result;
  // The shared front end: nesting refused before nlohmann-json recurses (a 100 000-deep value
  // used to overflow the stack in dump()), syntax errors and 1e400 at their line and column.
  auto parsed = common::detail::parse_json<json>(text, file_name);
  if (!parsed.ok()) {
    result.diagnostics.push_back(std::move(*parsed.error));
    return result;
  }
  const json& root = *parsed.document;
  Params params = table_a1();
  Loader loader(text, file_name, result.diagnostics);
  loader.load(root, params);
  if (result.diagnostics.empty()) {
    // A physically impossible value: at its number when the file gives it.
    for (const ParamError& e : validate(params)) loader.value_error(e.path, e.message);
  }
  if (result.diagnostics.empty()) result.params = params;
  return result;
}

ParamsLoad load_params_file(const std::string& path) {
  common::TextFile file = common::read_text_file(path, common::kMaxTextFileBytes, "vehicle file");
  if (!file.ok()) {
    ParamsLoad result;
    result.diagnostics.push_back(std::move(*file.error));
    return result;
  }
  return parse_params(file.text, path);
}

std::string params_to_json(const Params& params, std::string_view name) {
  json root = json::object();
  root["name"] = std::string(name);
  Params copy = params;
  for (const Field& f : fields()) {
    const Unit& unit = units_of(f.dimension).front();
    root[json::json_pointer(f.path)] = {{"value", f.member(copy) / unit.to_si},
                                        {"unit", std::string(unit.name)}};
  }
  root[json::json_pointer(std::string(kIntegratorPath))] = std::string(name_of(params.integrator));
  return root.dump(2) + "\n";
}

}  // namespace fuzzynav::vehicle
