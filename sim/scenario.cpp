// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/scenario.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <system_error>
#include <type_traits>

#include "common/detail/json.hpp"
#include "common/json.hpp"
#include "common/text_file.hpp"
#include "control/controller.hpp"

namespace fuzzynav::sim {

namespace {
constexpr std::array<std::pair<std::string_view, ControllerKind>, 2> kControllerNames{
    {{"kinematic", ControllerKind::Kinematic}, {"dynamic", ControllerKind::Dynamic}}};
constexpr std::array<std::pair<std::string_view, EngineKind>, 2> kEngineNames{
    {{"native", EngineKind::Native}, {"fuzzylite", EngineKind::Fuzzylite}}};
constexpr std::array<std::pair<std::string_view, IntegratorChoice>, 3> kIntegratorNames{
    {{"vehicle", IntegratorChoice::Vehicle},
     {"rk4", IntegratorChoice::Rk4},
     {"semi-implicit-euler", IntegratorChoice::SemiImplicitEuler}}};
}  // namespace

std::span<const std::pair<std::string_view, ControllerKind>> controller_names() { return kControllerNames; }
std::span<const std::pair<std::string_view, EngineKind>> engine_names() { return kEngineNames; }
std::span<const std::pair<std::string_view, IntegratorChoice>> integrator_names() { return kIntegratorNames; }
std::string_view name_of(IntegratorChoice kind) {
  for (const auto& [name, value] : kIntegratorNames)
    if (value == kind) return name;
  return "?";
}
std::string_view name_of(ControllerKind kind) {
  for (const auto& [name, value] : kControllerNames)
    if (value == kind) return name;
  return "?";
}
std::string_view name_of(EngineKind kind) {
  for (const auto& [name, value] : kEngineNames)
    if (value == kind) return name;
  return "?";
}

long Timing::physics_steps_per_navigation() const { return std::lround(navigation_period / physics_step); }

namespace {

using Json = nlohmann::ordered_json;

// A diagnostic waiting for its position: `locate` is the JSON pointer to find in the text
// (the parent object for a missing member), `member_name` points at the member's name.
struct Pending {
  std::string json_path;
  std::string locate;
  bool member_name = false;
  std::string message;
};

struct Context {
  std::vector<Pending> errors;
  void error(std::string path, std::string message) {
    errors.push_back({path, path, false, std::move(message)});
  }
};

std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string limits_text(const Limits& limits) {
  constexpr double kBig = std::numeric_limits<double>::max();
  if (limits.max == kBig) return std::string(limits.min_open ? "> " : ">= ") + number_text(limits.min);
  if (limits.min == -kBig) return std::string(limits.max_open ? "< " : "<= ") + number_text(limits.max);
  return std::string("in ") + (limits.min_open ? "(" : "[") + number_text(limits.min) + ", " +
         number_text(limits.max) + (limits.max_open ? ")" : "]");
}

bool within(double value, const Limits& limits) {
  if (!std::isfinite(value)) return false;
  if (limits.min_open ? !(value > limits.min) : !(value >= limits.min)) return false;
  if (limits.max_open ? !(value < limits.max) : !(value <= limits.max)) return false;
  return true;
}

template <class T>
struct is_vector : std::false_type {};
template <class T>
struct is_vector<std::vector<T>> : std::true_type {};
template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};
template <class T>
struct is_variant : std::false_type {};
template <class... T>
struct is_variant<std::variant<T...>> : std::true_type {};

template <class Enum>
std::span<const std::pair<std::string_view, Enum>> enum_names() {
  if constexpr (std::is_same_v<Enum, ControllerKind>)
    return controller_names();
  else if constexpr (std::is_same_v<Enum, IntegratorChoice>)
    return integrator_names();
  else
    return engine_names();
}

class Reader;
template <class T>
void read_value(const Json& node, const std::string& path, T& value, const Field& field, Context& context);

// Visits the members of one JSON object; remembers which names were asked for, so that
// finish() can report members nobody reads (a misspelt name is an error, not ignored).
class Reader {
 public:
  Reader(const Json& object, std::string path, Context& context)
      : object_(object), path_(std::move(path)), context_(context) {}

  template <class T>
  void operator()(std::string_view key, T& value, Field field = {}) {
    known_.emplace_back(key);
    const auto found = object_.find(std::string(key));
    if (found == object_.end()) {
      if (field.required)
        context_.errors.push_back({common::json_pointer_join(path_, key), path_, false,
                                   "missing member \"" + std::string(key) + "\""});
      return;
    }
    read_value(*found, common::json_pointer_join(path_, key), value, field, context_);
  }

  void metadata(std::string_view key, std::string& value) {
    known_.emplace_back(key);
    const auto found = object_.find(std::string(key));
    if (found == object_.end()) return;
    if (!found->is_object()) {
      context_.error(common::json_pointer_join(path_, key),
                     "expected an object, found " + common::detail::describe_json_value(*found, true));
      return;
    }
    value = found->dump();
  }

  void finish() {
    for (const auto& [key, unused] : object_.items()) {
      (void)unused;
      if (key == "$schema") continue;
      bool known = false;
      for (const std::string& k : known_) known = known || k == key;
      if (known) continue;
      std::string message = "unknown member \"" + key + "\"";
      const std::string suggestion = dsl::closest_name(key, std::span<const std::string>(known_));
      if (!suggestion.empty()) message += "; did you mean \"" + suggestion + "\"?";
      context_.errors.push_back(
          {common::json_pointer_join(path_, key), common::json_pointer_join(path_, key), true, message});
    }
  }

 private:
  const Json& object_;
  std::string path_;
  Context& context_;
  std::vector<std::string> known_;
};

void read_point(const Json& node, const std::string& path, Vec2& point, Context& context) {
  if (!node.is_array() || node.size() != 2 || !node[0].is_number() || !node[1].is_number()) {
    context.error(path, "expected a point [x, y] of two numbers, found " +
                            (node.is_array() ? "an array of " + std::to_string(node.size()) + " elements"
                                             : common::detail::describe_json_value(node, true)));
    return;
  }
  const double x = node[0].get<double>(), y = node[1].get<double>();
  const Limits coordinate = Limits::between(-kMaxCoordinate, kMaxCoordinate);
  if (!within(x, coordinate) || !within(y, coordinate)) {
    context.error(path, "coordinates must be " + limits_text(coordinate) + " m");
    return;
  }
  point = {x, y};
}

template <class Variant, std::size_t I = 0>
bool read_alternative(const Json& node, const std::string& path, std::string_view type, Variant& value,
                      Context& context) {
  if constexpr (I < std::variant_size_v<Variant>) {
    using Alternative = std::variant_alternative_t<I, Variant>;
    if (type == Alternative::kType) {
      Alternative alternative;
      Reader reader(node, path, context);
      std::string type_member;
      reader("type", type_member);
      alternative.serialize(reader);
      reader.finish();
      value = std::move(alternative);
      return true;
    }
    return read_alternative<Variant, I + 1>(node, path, type, value, context);
  } else {
    return false;
  }
}

template <class Variant, std::size_t I = 0>
void alternative_names(std::vector<std::string>& names) {
  if constexpr (I < std::variant_size_v<Variant>) {
    names.emplace_back(std::variant_alternative_t<I, Variant>::kType);
    alternative_names<Variant, I + 1>(names);
  }
}

template <class T>
void read_value(const Json& node, const std::string& path, T& value, const Field& field, Context& context) {
  if constexpr (std::is_same_v<T, bool>) {
    if (!node.is_boolean())
      return context.error(
          path, "expected true or false, found " + common::detail::describe_json_value(node, true));
    value = node.get<bool>();
  } else if constexpr (std::is_same_v<T, double>) {
    if (!node.is_number())
      return context.error(path,
                           "expected a number, found " + common::detail::describe_json_value(node, true));
    const double number = node.get<double>();
    if (!within(number, field.limits))
      return context.error(
          path, "the value " + node.dump() + " is out of range: it must be " + limits_text(field.limits));
    value = number;
  } else if constexpr (std::is_same_v<T, int>) {
    if (!node.is_number_integer())
      return context.error(
          path, "expected a whole number, found " + common::detail::describe_json_value(node, true));
    const auto number = node.get<std::int64_t>();
    if (node.is_number_unsigned() && node.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
      return context.error(
          path, "the value " + node.dump() + " is out of range: it must be " + limits_text(field.limits));
    if (!within(static_cast<double>(number), field.limits))
      return context.error(
          path, "the value " + node.dump() + " is out of range: it must be " + limits_text(field.limits));
    value = static_cast<int>(number);
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    if (!node.is_number_unsigned())
      return context.error(
          path, "expected a whole number >= 0, found " + common::detail::describe_json_value(node, true));
    value = node.get<std::uint64_t>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!node.is_string())
      return context.error(path,
                           "expected a string, found " + common::detail::describe_json_value(node, true));
    value = node.get<std::string>();
  } else if constexpr (std::is_enum_v<T>) {
    const auto names = enum_names<T>();
    std::vector<std::string> candidates;
    for (const auto& [name, unused] : names) candidates.emplace_back(name);
    std::string list;
    for (const std::string& name : candidates) list += (list.empty() ? "\"" : ", \"") + name + "\"";
    if (!node.is_string())
      return context.error(
          path, "expected one of " + list + ", found " + common::detail::describe_json_value(node, true));
    const std::string text = node.get<std::string>();
    for (const auto& [name, kind] : names)
      if (name == text) {
        value = kind;
        return;
      }
    std::string message = "unknown value \"" + text + "\": expected one of " + list;
    const std::string suggestion = dsl::closest_name(text, std::span<const std::string>(candidates));
    if (!suggestion.empty()) message += "; did you mean \"" + suggestion + "\"?";
    context.error(path, message);
  } else if constexpr (std::is_same_v<T, Vec2>) {
    read_point(node, path, value, context);
  } else if constexpr (std::is_same_v<T, Wall>) {
    if (node.is_array()) {  // shorthand: a wall written as its list of points
      read_value(node, path, value.points, field, context);
      return;
    }
    if (!node.is_object())
      return context.error(path, "expected a wall (an object or a list of points), found " +
                                     common::detail::describe_json_value(node, true));
    Reader reader(node, path, context);
    value.serialize(reader);
    reader.finish();
  } else if constexpr (is_vector<T>::value) {
    if (!node.is_array())
      return context.error(path,
                           "expected an array, found " + common::detail::describe_json_value(node, true));
    if (node.size() > kMaxArrayElements)
      return context.error(path, "too many elements (" + std::to_string(node.size()) + "; at most " +
                                     std::to_string(kMaxArrayElements) + ")");
    value.clear();
    value.resize(node.size());
    for (std::size_t i = 0; i < node.size(); ++i)
      read_value(node[i], common::json_pointer_join(path, i), value[i], Field{}, context);
  } else if constexpr (is_optional<T>::value) {
    typename T::value_type inner{};
    const std::size_t errors_before = context.errors.size();
    read_value(node, path, inner, field, context);
    if (context.errors.size() == errors_before) value = inner;
  } else if constexpr (is_variant<T>::value) {
    std::vector<std::string> types;
    alternative_names<T>(types);
    std::string list;
    for (const std::string& name : types) list += (list.empty() ? "\"" : ", \"") + name + "\"";
    if (!node.is_object())
      return context.error(path,
                           "expected an object, found " + common::detail::describe_json_value(node, true));
    const auto type = node.find("type");
    if (type == node.end()) {
      context.errors.push_back({common::json_pointer_join(path, "type"), path, false,
                                "missing member \"type\" (one of " + list + ")"});
      return;
    }
    if (!type->is_string())
      return context.error(
          common::json_pointer_join(path, "type"),
          "expected one of " + list + ", found " + common::detail::describe_json_value(*type, true));
    const std::string name = type->get<std::string>();
    if (!read_alternative(node, path, name, value, context)) {
      std::string message = "unknown type \"" + name + "\": expected one of " + list;
      const std::string suggestion = dsl::closest_name(name, std::span<const std::string>(types));
      if (!suggestion.empty()) message += "; did you mean \"" + suggestion + "\"?";
      context.error(common::json_pointer_join(path, "type"), message);
    }
  } else {
    if (!node.is_object())
      return context.error(path,
                           "expected an object, found " + common::detail::describe_json_value(node, true));
    Reader reader(node, path, context);
    value.serialize(reader);
    reader.finish();
  }
}

// ---- writing -------------------------------------------------------------------------------

template <class T>
Json write_value(const T& value);

class Writer {
 public:
  explicit Writer(Json& object) : object_(object) {}
  template <class T>
  void operator()(std::string_view key, const T& value, Field = {}) {
    if constexpr (is_optional<T>::value) {
      if (!value) return;
    }
    object_[std::string(key)] = write_value(value);
  }
  void metadata(std::string_view key, const std::string& value) {
    Json parsed = Json::object();
    if (!value.empty()) {
      try {
        parsed = Json::parse(value);
      } catch (const nlohmann::json::exception&) {
        parsed = Json::object();
      }
    }
    object_[std::string(key)] = std::move(parsed);
  }

 private:
  Json& object_;
};

template <class T>
Json write_value(const T& value) {
  if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, double> || std::is_same_v<T, int> ||
                std::is_same_v<T, std::uint64_t> || std::is_same_v<T, std::string>) {
    return Json(value);
  } else if constexpr (std::is_enum_v<T>) {
    return Json(std::string(name_of(value)));
  } else if constexpr (std::is_same_v<T, Vec2>) {
    return Json::array({value.x, value.y});
  } else if constexpr (is_vector<T>::value) {
    Json array = Json::array();
    for (const auto& element : value) array.push_back(write_value(element));
    return array;
  } else if constexpr (is_optional<T>::value) {
    return write_value(*value);
  } else if constexpr (is_variant<T>::value) {
    return std::visit(
        [](const auto& alternative) {
          using Alternative = std::decay_t<decltype(alternative)>;
          Json object = Json::object();
          object["type"] = std::string(Alternative::kType);
          Alternative copy = alternative;
          Writer writer(object);
          copy.serialize(writer);
          return object;
        },
        value);
  } else {
    Json object = Json::object();
    T copy = value;
    Writer writer(object);
    copy.serialize(writer);
    return object;
  }
}

// Pretty printing with short arrays of numbers (points, sizes) kept on one line.
bool is_inline(const Json& node) {
  if (!node.is_array()) return !node.is_object();
  for (const Json& element : node)
    if (element.is_object() || (element.is_array() && !element.empty() && element[0].is_array()))
      return false;
  return node.dump().size() <= 96;
}

void pretty(const Json& node, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const std::string inner(static_cast<std::size_t>(indent + 2), ' ');
  if (node.is_object()) {
    if (node.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (const auto& [key, value] : node.items()) {
      if (!first) out += ",\n";
      first = false;
      out += inner + Json(key).dump() + ": ";
      pretty(value, indent + 2, out);
    }
    out += "\n" + pad + "}";
  } else if (node.is_array() && !is_inline(node)) {
    out += "[\n";
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (i > 0) out += ",\n";
      out += inner;
      pretty(node[i], indent + 2, out);
    }
    out += "\n" + pad + "]";
  } else if (node.is_array()) {
    out += "[";
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (i > 0) out += ", ";
      out += node[i].dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    }
    out += "]";
  } else {
    out += node.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
}

// ---- checks that involve more than one field -----------------------------------------------

double signed_area(const std::vector<Vec2>& points) {
  double twice = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) twice += cross(points[i], points[(i + 1) % points.size()]);
  return 0.5 * twice;
}

// -1, 0, +1: the turn a -> b -> c (clockwise, collinear, counter-clockwise).
int orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double turn = cross(b - a, c - a);
  return turn > 0.0 ? 1 : (turn < 0.0 ? -1 : 0);
}

// Whether p, collinear with a and b, lies on the segment a-b.
bool on_segment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

bool segments_meet(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a),
            o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

// The first pair of edges (i, j), i < j, of the closed polygon that meet other than at the
// vertex two neighbouring edges share (or overlap along a line there). Edge k runs from point k
// to point k + 1 (the last back to the first). Edges are swept in order of their smallest x,
// so only edges whose x ranges overlap are compared.
std::optional<std::pair<std::size_t, std::size_t>> self_intersection(const std::vector<Vec2>& points) {
  const std::size_t n = points.size();
  const auto from = [&](std::size_t k) { return points[k]; };
  const auto to = [&](std::size_t k) { return points[(k + 1) % n]; };
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::min(from(a).x, to(a).x) < std::min(from(b).x, to(b).x);
  });
  std::optional<std::pair<std::size_t, std::size_t>> first;
  for (std::size_t u = 0; u < n; ++u) {
    const std::size_t i = order[u];
    const double max_x = std::max(from(i).x, to(i).x);
    for (std::size_t v = u + 1; v < n; ++v) {
      const std::size_t j = order[v];
      if (std::min(from(j).x, to(j).x) > max_x) break;
      const std::size_t lo = std::min(i, j), hi = std::max(i, j);
      const bool neighbours = hi == lo + 1 || (lo == 0 && hi == n - 1);
      if (neighbours) {
        // Neighbours share a vertex; they are wrong only when they fold back along one line.
        const Vec2 shared = hi == lo + 1 ? to(lo) : from(lo);
        const Vec2 a = hi == lo + 1 ? from(lo) : to(lo);
        const Vec2 b = hi == lo + 1 ? to(hi) : from(hi);
        if (orientation(a, shared, b) != 0 || dot(a - shared, b - shared) <= 0.0) continue;
      } else if (!segments_meet(from(i), to(i), from(j), to(j))) {
        continue;
      }
      if (!first || std::pair(lo, hi) < *first) first = std::pair(lo, hi);
    }
  }
  return first;
}

void check_polygon(const std::vector<Vec2>& points, const std::string& path, std::string_view what,
                   Context& context) {
  if (points.size() < 3) {
    context.error(path,
                  std::string(what) + " needs at least 3 points, found " + std::to_string(points.size()));
    return;
  }
  // Points on one line (or repeated) have zero area and fold back on themselves: say that. A
  // symmetric bowtie has zero signed area too, but its points are not collinear: it crosses
  // itself, and says so.
  std::size_t distinct = 1;
  while (distinct < points.size() && points[distinct].x == points[0].x && points[distinct].y == points[0].y)
    ++distinct;
  bool collinear = true;
  for (std::size_t k = distinct + 1; k < points.size() && collinear; ++k)
    collinear = orientation(points[0], points[distinct], points[k]) == 0;
  if (collinear) {
    context.error(path, std::string(what) + " has zero area (its points are collinear or repeated)");
    return;
  }
  if (const auto crossing = self_intersection(points)) {
    const auto [i, j] = *crossing;
    const std::size_t n = points.size();
    context.error(common::json_pointer_join(path, i),
                  std::string(what) + " crosses itself: its edge from point " + std::to_string(i) + " to " +
                      std::to_string((i + 1) % n) + " meets the edge from point " + std::to_string(j) +
                      " to " + std::to_string((j + 1) % n) +
                      " (a polygon's edges may meet only at shared corners)");
    return;
  }
  if (std::abs(signed_area(points)) < 1e-9)
    context.error(path, std::string(what) + " has zero area (its points are collinear or repeated)");
}

void check_scenario(const Scenario& s, Context& context) {
  for (std::size_t i = 0; i < s.walls.size(); ++i) {
    const Wall& wall = s.walls[i];
    const std::string path = common::json_pointer_join(common::json_pointer_join("/walls", i), "points");
    const std::size_t needed = wall.closed ? 3 : 2;
    if (wall.points.size() < needed) {
      context.error(path, "a " + std::string(wall.closed ? "closed " : "") + "wall needs at least " +
                              std::to_string(needed) + " points, found " +
                              std::to_string(wall.points.size()));
      continue;
    }
    for (std::size_t p = 0; p + 1 < wall.points.size(); ++p)
      if (length(wall.points[p + 1] - wall.points[p]) < 1e-9)
        context.error(common::json_pointer_join(path, p + 1),
                      "repeats the previous point (a wall segment of zero length)");
  }
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const std::string path = common::json_pointer_join("/obstacles", i);
    if (const auto* rectangle = std::get_if<RectangleObstacle>(&s.obstacles[i])) {
      if (!(rectangle->size.x > 0.0) || !(rectangle->size.y > 0.0))
        context.error(common::json_pointer_join(path, "size"),
                      "a rectangle's length and width must both be > 0");
    } else if (const auto* polygon = std::get_if<PolygonObstacle>(&s.obstacles[i])) {
      check_polygon(polygon->points, common::json_pointer_join(path, "points"), "a polygon", context);
    }
  }
  for (std::size_t i = 0; i < s.zones.size(); ++i)
    check_polygon(s.zones[i].polygon,
                  common::json_pointer_join(common::json_pointer_join("/zones", i), "polygon"), "a zone",
                  context);

  const Timing& timing = s.timing;
  const double ratio = timing.navigation_period / timing.physics_step;
  if (ratio < 1.0 - 1e-9) {
    context.error("/timing/navigation_period", "the navigation period must be at least one physics step (" +
                                                   number_text(timing.physics_step) + " s)");
  } else if (std::abs(ratio - std::round(ratio)) > 1e-6 * ratio) {
    // Relative tolerance: 0.05 / 0.001 is 50.000000000000007 in binary floating point.
    context.error("/timing/navigation_period", "the navigation period (" +
                                                   number_text(timing.navigation_period) +
                                                   " s) must be a whole multiple of the physics step (" +
                                                   number_text(timing.physics_step) + " s)");
  }
  // The controller runs every control::kControlPeriod (5 ms) on whole physics steps, and the
  // navigator hands it a command every navigation period: a longer physics step would make the
  // controller run late (a goal became a collision), a shorter navigation period would
  // command it faster than it runs.
  if (timing.physics_step > control::kControlPeriod + 1e-12)
    context.error("/timing/physics_step", "the physics step (" + number_text(timing.physics_step) +
                                              " s) must not exceed the controller's period (" +
                                              number_text(control::kControlPeriod) + " s)");
  else if (timing.navigation_period < control::kControlPeriod - 1e-12)
    context.error("/timing/navigation_period", "the navigation period (" +
                                                   number_text(timing.navigation_period) +
                                                   " s) must be at least the controller's period (" +
                                                   number_text(control::kControlPeriod) + " s)");
  if (s.sensors.nothing_seen < s.sensors.range)
    context.error("/sensors/nothing_seen",
                  "the \"nothing seen\" reading (" + number_text(s.sensors.nothing_seen) +
                      " m) must be at least the sensor range (" + number_text(s.sensors.range) + " m)");
}

std::string resolve_path(const std::string& written, const std::filesystem::path& base) {
  if (written.empty()) return written;
  std::filesystem::path path(written);
  if (path.is_relative()) path = base / path;
  std::error_code error;
  std::filesystem::path absolute = std::filesystem::absolute(path, error);
  return (error ? path : absolute).lexically_normal().string();
}

std::string relative_path(const std::string& stored, const std::filesystem::path& directory) {
  if (stored.empty() || directory.empty()) return stored;
  std::error_code error;
  const std::filesystem::path absolute_directory = std::filesystem::absolute(directory, error);
  if (error) return stored;
  const std::filesystem::path relative =
      std::filesystem::path(stored).lexically_proximate(absolute_directory.lexically_normal());
  return relative.empty() ? stored : relative.generic_string();
}

// One set of limits (docs/architecture.md): the scenario's depth limit is the shared one.
static_assert(kMaxNestingDepth == common::kMaxJsonDepth);

}  // namespace

ScenarioLoad parse_scenario(std::string_view text, const std::string& file_name,
                            const std::filesystem::path& base_directory) {
  ScenarioLoad result;
  if (text.size() > kMaxScenarioFileBytes) {
    dsl::Diagnostic d;
    d.file = file_name;
    d.message = "the scenario is " + std::to_string(text.size()) + " bytes, more than the limit of " +
                std::to_string(kMaxScenarioFileBytes);
    result.diagnostics.push_back(std::move(d));
    return result;
  }
  auto parsed = common::detail::parse_json<Json>(text, file_name, kMaxNestingDepth);
  if (!parsed.ok()) {
    result.diagnostics.push_back(std::move(*parsed.error));
    return result;
  }
  const Json& document = *parsed.document;

  Context context;
  Scenario scenario;
  if (!document.is_object()) {
    context.error(
        "", "a scenario must be a JSON object, found " + common::detail::describe_json_value(document, true));
  } else {
    Reader reader(document, "", context);
    scenario.serialize(reader);
    reader.finish();
    if (context.errors.empty()) check_scenario(scenario, context);
  }

  const common::JsonIndex positions(context.errors.empty() ? std::string_view() : text);
  for (const Pending& pending : context.errors) {
    // The path may not exist in the text (a wall written as a bare list of points has no
    // "points" member): the index falls back to its longest existing prefix.
    const std::size_t offset = positions.nearest_offset(pending.locate, pending.member_name);
    result.diagnostics.push_back(common::diagnostic_at(text, file_name, offset, pending.message,
                                                       pending.json_path.empty() ? "/" : pending.json_path));
  }
  if (!result.diagnostics.empty()) return result;

  const std::filesystem::path base = base_directory.empty() ? std::filesystem::path(".") : base_directory;
  scenario.vehicle = resolve_path(scenario.vehicle, base);
  scenario.rulebase = resolve_path(scenario.rulebase, base);
  scenario.navigator = resolve_path(scenario.navigator, base);
  for (GroundZone& zone : scenario.zones) {
    const Ground ground = zone.ground(scenario.ground);
    zone.mu = ground.mu;
    zone.rolling_resistance = ground.rolling_resistance;
    zone.slope = ground.slope;
    zone.slope_direction = ground.slope_direction;
  }
  result.scenario = std::move(scenario);
  return result;
}

dsl::Diagnostic scenario_error_at(const std::string& file, const std::string& pointer, std::string message) {
  common::TextFile read =
      file.empty() ? common::TextFile{} : common::read_text_file(file, kMaxScenarioFileBytes, "scenario");
  if (file.empty() || !read.ok()) {
    dsl::Diagnostic d = common::file_error(file, std::move(message));
    d.json_path = pointer;
    return d;
  }
  const common::JsonIndex index(read.text);
  return common::diagnostic_at(read.text, file, index.nearest_offset(pointer), std::move(message), pointer);
}

ScenarioLoad load_scenario(const std::filesystem::path& file) {
  common::TextFile read = common::read_text_file(file, kMaxScenarioFileBytes, "scenario");
  if (!read.ok()) {
    ScenarioLoad result;
    result.diagnostics.push_back(std::move(*read.error));
    return result;
  }
  std::filesystem::path base = file.parent_path();
  if (base.empty()) base = ".";
  return parse_scenario(read.text, file.string(), base);
}

std::string to_json_text(const Scenario& scenario, const std::filesystem::path& paths_relative_to) {
  Scenario copy = scenario;
  copy.vehicle = relative_path(copy.vehicle, paths_relative_to);
  copy.rulebase = relative_path(copy.rulebase, paths_relative_to);
  copy.navigator = relative_path(copy.navigator, paths_relative_to);
  const Json document = write_value(copy);
  std::string out;
  pretty(document, 0, out);
  out += "\n";
  return out;
}

}  // namespace fuzzynav::sim
