// SPDX-License-Identifier: GPL-3.0-or-later
// The navigator file reader and writer (nav/navigator.hpp). One list of members per struct
// (`visit` below) drives both, so that the reader, the writer and the defaults cannot disagree.
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <type_traits>

#include "common/detail/json.hpp"
#include "common/json.hpp"
#include "common/text_file.hpp"
#include "nav/navigator.hpp"

namespace fuzzynav::nav {

namespace {

using Json = nlohmann::ordered_json;
constexpr double kPi = 3.141592653589793;

// The accepted values of a number (bounds inclusive unless open); non-finite values never are.
struct Range {
  double min = -std::numeric_limits<double>::max();
  double max = std::numeric_limits<double>::max();
  bool min_open = false;
  bool max_open = false;
};
constexpr Range between(double min, double max) { return {min, max, false, false}; }
constexpr Range positive(double max) { return {0.0, max, true, false}; }
constexpr Range non_negative(double max) { return {0.0, max, false, false}; }
constexpr Range negative(double min) { return {min, 0.0, false, true}; }

std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string range_text(const Range& r) {
  return std::string("in ") + (r.min_open ? "(" : "[") + number_text(r.min) + ", " + number_text(r.max) +
         (r.max_open ? ")" : "]");
}

bool within(double value, const Range& r) {
  if (!std::isfinite(value)) return false;
  if (r.min_open ? !(value > r.min) : !(value >= r.min)) return false;
  return r.max_open ? value < r.max : value <= r.max;
}

constexpr std::array<std::pair<std::string_view, PlannerAlgorithm>, 2> kAlgorithms{
    {{"dstar_lite", PlannerAlgorithm::DStarLite}, {"astar", PlannerAlgorithm::AStar}}};

// A diagnostic waiting for its position (the parent object's for a missing member).
struct Pending {
  std::string json_path;
  std::string locate;
  bool member_name = false;
  std::string message;
};

struct Context {
  std::vector<Pending> errors;
  void error(const std::string& path, std::string message) {
    errors.push_back({path, path, false, std::move(message)});
  }
  void error_at_name(const std::string& path, std::string message) {
    errors.push_back({path, path, true, std::move(message)});
  }
};

std::string quoted_list(std::span<const std::string> names) {
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "\"" : ", \"") + name + "\"";
  return list;
}

// Reads the members of one object; finish() reports those nobody asked for.
class Reader {
 public:
  Reader(const Json& object, std::string path, Context& context)
      : object_(object), path_(std::move(path)), context_(context) {}

  const Json* member(std::string_view key, bool required = false) {
    known_.emplace_back(key);
    const auto found = object_.find(std::string(key));
    if (found != object_.end()) return &*found;
    if (required)
      context_.errors.push_back({common::json_pointer_join(path_, key), path_, false,
                                 "missing member \"" + std::string(key) + "\""});
    return nullptr;
  }
  std::string path_of(std::string_view key) const { return common::json_pointer_join(path_, key); }

  void operator()(std::string_view key, double& value, Range range, bool required = false) {
    if (const Json* node = member(key, required)) read_number(*node, path_of(key), value, range);
  }
  void operator()(std::string_view key, std::optional<double>& value, Range range) {
    if (const Json* node = member(key)) {
      double number = 0.0;
      if (read_number(*node, path_of(key), number, range)) value = number;
    }
  }
  void operator()(std::string_view key, int& value, Range range) {
    if (const Json* node = member(key)) read_integer(*node, path_of(key), value, range);
  }
  void operator()(std::string_view key, std::optional<int>& value, Range range) {
    if (const Json* node = member(key)) {
      int number = 0;
      if (read_integer(*node, path_of(key), number, range)) value = number;
    }
  }
  void operator()(std::string_view key, bool& value) {
    if (const Json* node = member(key)) {
      if (!node->is_boolean())
        return context_.error(path_of(key), "expected true or false, found " +
                                                common::detail::describe_json_value(*node, true));
      value = node->get<bool>();
    }
  }
  void operator()(std::string_view key, std::uint64_t& value) {
    if (const Json* node = member(key)) {
      if (!node->is_number_unsigned())
        return context_.error(path_of(key), "expected a whole number >= 0, found " +
                                                common::detail::describe_json_value(*node, true));
      value = node->get<std::uint64_t>();
    }
  }
  void operator()(std::string_view key, std::string& value, bool required = false) {
    if (const Json* node = member(key, required)) read_string(*node, path_of(key), value);
  }
  void operator()(std::string_view key, PlannerAlgorithm& value) {
    const Json* node = member(key);
    if (!node) return;
    std::vector<std::string> names;
    for (const auto& [name, unused] : kAlgorithms) names.emplace_back(name);
    std::string text;
    if (!node->is_string())
      return context_.error(path_of(key), "expected one of " + quoted_list(names) + ", found " +
                                              common::detail::describe_json_value(*node, true));
    text = node->get<std::string>();
    for (const auto& [name, algorithm] : kAlgorithms)
      if (name == text) {
        value = algorithm;
        return;
      }
    std::string message = "unknown planner \"" + text + "\": expected one of " + quoted_list(names);
    const std::string suggestion = common::closest_name(text, std::span<const std::string>(names));
    if (!suggestion.empty()) message += "; did you mean \"" + suggestion + "\"?";
    context_.error(path_of(key), message);
  }

  bool read_string(const Json& node, const std::string& path, std::string& out) {
    if (!node.is_string()) {
      context_.error(path, "expected a string, found " + common::detail::describe_json_value(node, true));
      return false;
    }
    out = node.get<std::string>();
    return true;
  }

  void finish() {
    for (const auto& [key, unused] : object_.items()) {
      (void)unused;
      if (key == "$schema" || std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
      std::string message = "unknown member \"" + key + "\"";
      const std::string suggestion = common::closest_name(key, std::span<const std::string>(known_));
      if (!suggestion.empty()) message += "; did you mean \"" + suggestion + "\"?";
      context_.error_at_name(path_of(key), message);
    }
  }

 private:
  bool read_number(const Json& node, const std::string& path, double& out, const Range& range) {
    if (!node.is_number()) {
      context_.error(path, "expected a number, found " + common::detail::describe_json_value(node, true));
      return false;
    }
    const double number = node.get<double>();
    if (!within(number, range)) {
      context_.error(path, "the value " + node.dump() + " is out of range: it must be " + range_text(range));
      return false;
    }
    out = number;
    return true;
  }
  bool read_integer(const Json& node, const std::string& path, int& out, const Range& range) {
    if (!node.is_number_integer() ||
        (node.is_number_unsigned() && node.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))) {
      context_.error(path, "expected a whole number " + range_text(range) + ", found " +
                               common::detail::describe_json_value(node, true));
      return false;
    }
    const auto number = node.get<std::int64_t>();
    if (!within(static_cast<double>(number), range)) {
      context_.error(path, "the value " + node.dump() + " is out of range: it must be " + range_text(range));
      return false;
    }
    out = static_cast<int>(number);
    return true;
  }

  const Json& object_;
  std::string path_;
  Context& context_;
  std::vector<std::string> known_;
};

// Writes the members in the same order (every member, defaults included).
class Writer {
 public:
  explicit Writer(Json& object) : object_(object) {}
  template <class T, class... Options>
  void operator()(std::string_view key, const T& value, Options&&...) {
    if constexpr (std::is_same_v<T, std::optional<double>> || std::is_same_v<T, std::optional<int>>) {
      if (value) object_[std::string(key)] = *value;
    } else if constexpr (std::is_same_v<T, PlannerAlgorithm>) {
      object_[std::string(key)] = std::string(name_of(value));
    } else {
      object_[std::string(key)] = value;
    }
  }

 private:
  Json& object_;
};

// ---- the members of each part, once ---------------------------------------------------------

template <class V, class S>
void visit_sector(V& v, S& s) {
  v("centre", s.centre, between(-100.0, 100.0), true);
  v("cone_width", s.cone_width, Range{0.0, 2.0 * kPi, true, false});
  v("rays", s.rays, between(1, 1000));
  v("range", s.range, positive(100.0));
  v("nothing_seen", s.nothing_seen, positive(100.0));
}

template <class V, class S>
void visit_scanner(V& v, S& s) {
  v("enabled", s.enabled);
  v("fov", s.fov, Range{0.0, 2.0 * kPi, true, false});
  v("rays", s.rays, between(1, 100000));
  v("range", s.range, positive(100.0));
  v("noise_sigma", s.noise_sigma, non_negative(10.0));
  v("period", s.period, between(1e-3, 1e3));
  v("seed", s.seed);
}

template <class V, class S>
void visit_map(V& v, S& s) {
  v("enabled", s.enabled);
  v("resolution", s.resolution, between(0.01, 2.0));
  v("margin", s.margin, non_negative(1000.0));
  v("hit", s.hit, positive(100.0));
  v("miss", s.miss, negative(-100.0));
  v("min_log_odds", s.min_log_odds, negative(-1000.0));
  v("max_log_odds", s.max_log_odds, positive(1000.0));
  v("occupied", s.occupied, between(-1000.0, 1000.0));
  v("inflation", s.inflation, non_negative(10.0));
  v("clearance", s.clearance, non_negative(10.0));
  v("use_sectors", s.use_sectors);
  v("use_scanner", s.use_scanner);
  v("max_ray_length", s.max_ray_length, non_negative(100.0));
}

template <class V, class S>
void visit_planner(V& v, S& s) {
  v("enabled", s.enabled);
  v("algorithm", s.algorithm);
  v("lookahead", s.lookahead, positive(100.0));
  v("clearance_weight", s.clearance_weight, non_negative(1e6));
  v("unreachable_after", s.unreachable_after, positive(1e6));
  v("replan_period", s.replan_period, non_negative(1e3));
}

template <class V, class S>
void visit_recovery(V& v, S& s) {
  v("enabled", s.enabled);
  v("window", s.window, positive(1e6));
  v("min_progress", s.min_progress, non_negative(1e3));
  v("backoff_speed", s.backoff_speed, non_negative(10.0));
  v("backoff_distance", s.backoff_distance, non_negative(100.0));
  v("backoff_time", s.backoff_time, non_negative(1e3));
  v("turn_rate", s.turn_rate, positive(10.0));
  v("turn_tolerance", s.turn_tolerance, Range{0.0, kPi, true, false});
  v("turn_time", s.turn_time, non_negative(1e3));
  v("max_attempts", s.max_attempts, between(0, 1e6));
  v("stop_distance", s.stop_distance, non_negative(10.0));
  v("brake_time", s.brake_time, non_negative(100.0));
}

// ---- reading ----------------------------------------------------------------------------------

std::optional<FeatureKind> feature_kind(std::string_view name) {
  for (const FeatureInfo& info : feature_catalogue())
    if (info.name == name) return info.kind;
  return std::nullopt;
}

void read_feature(const Json& node, const std::string& path, FeatureSpec& feature, Context& context) {
  std::vector<std::string> kinds;
  for (const FeatureInfo& info : feature_catalogue()) kinds.emplace_back(info.name);
  auto kind_of = [&](const Json& name_node, const std::string& at) -> bool {
    if (!name_node.is_string()) {
      context.error(at, "expected a feature name (one of " + quoted_list(kinds) + "), found " +
                            common::detail::describe_json_value(name_node, true));
      return false;
    }
    const std::string name = name_node.get<std::string>();
    if (const auto kind = feature_kind(name)) {
      feature.kind = *kind;
      return true;
    }
    std::string message = "unknown feature \"" + name + "\": expected one of " + quoted_list(kinds);
    const std::string suggestion = common::closest_name(name, std::span<const std::string>(kinds));
    if (!suggestion.empty()) message += "; did you mean \"" + suggestion + "\"?";
    context.error(at, message);
    return false;
  };
  if (node.is_string()) {  // shorthand: "motion": "forward_speed"
    if (!kind_of(node, path)) return;
    if (feature.kind == FeatureKind::Sector || feature.kind == FeatureKind::PreviousOutput)
      context.error(path, "the feature \"" + std::string(name_of(feature.kind)) +
                              "\" needs parameters: write it as an object {\"feature\": \"" +
                              std::string(name_of(feature.kind)) + "\", ...}");
    return;
  }
  if (!node.is_object())
    return context.error(path,
                         "expected a feature (an object {\"feature\": NAME, ...} or a feature name), found " +
                             common::detail::describe_json_value(node, true));
  Reader reader(node, path, context);
  const Json* name = reader.member("feature", true);
  if (!name) return;
  if (!kind_of(*name, reader.path_of("feature"))) return;
  reader("clamp", feature.clamp);
  if (feature.kind == FeatureKind::Sector) visit_sector(reader, feature.sector);
  if (feature.kind == FeatureKind::PreviousOutput) reader("output", feature.output, true);
  reader.finish();
}

template <class Spec, class Visit>
void read_part(const Json* node, const std::string& path, Spec& spec, Visit visit, Context& context) {
  if (!node) return;
  if (!node->is_object())
    return context.error(path,
                         "expected an object, found " + common::detail::describe_json_value(*node, true));
  spec.enabled = true;  // present: on, unless it says "enabled": false
  Reader reader(*node, path, context);
  visit(reader, spec);
  reader.finish();
}

void check_navigator(const NavigatorSpec& s, Context& context) {
  const MapSpec& m = s.map;
  if (!(m.min_log_odds < m.occupied && m.occupied < m.max_log_odds))
    context.error("/layers/map/occupied", "the occupied threshold (" + number_text(m.occupied) +
                                              ") must lie between min_log_odds (" +
                                              number_text(m.min_log_odds) + ") and max_log_odds (" +
                                              number_text(m.max_log_odds) + ")");
  for (const FeatureSpec& f : s.inputs) {
    if (f.kind != FeatureKind::Sector) continue;
    if (f.sector.range && f.sector.nothing_seen && *f.sector.nothing_seen < *f.sector.range)
      context.error(common::json_pointer_join(common::json_pointer_join("/inputs", f.input), "nothing_seen"),
                    "the \"nothing seen\" reading (" + number_text(*f.sector.nothing_seen) +
                        " m) must be at least the sector's range (" + number_text(*f.sector.range) + " m)");
  }
  if (s.planner.enabled && !s.map.enabled)
    context.error("/layers/planner", "the planner needs the map: add \"map\": {} to /layers");
}

std::string resolve_path(const std::string& written, const std::filesystem::path& base) {
  if (written.empty()) return written;
  std::filesystem::path path(written);
  if (path.is_relative()) path = base / path;
  std::error_code error;
  const std::filesystem::path absolute = std::filesystem::absolute(path, error);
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

}  // namespace

// ---------------------------------------------------------------------------------------------

std::span<const FeatureInfo> feature_catalogue() {
  static constexpr std::array<FeatureInfo, 9> kCatalogue{{
      {"goal_bearing", FeatureKind::GoalBearing, "rad",
       "bearing of the goal relative to the heading, > 0 to the left, in (-pi, pi]: the planner's "
       "sub-goal when a planner runs, else the target"},
      {"goal_distance", FeatureKind::GoalDistance, "m", "distance from the reference point to that goal"},
      {"target_bearing", FeatureKind::TargetBearing, "rad",
       "bearing of the scenario's target, whatever the layers do"},
      {"target_distance", FeatureKind::TargetDistance, "m", "distance to the scenario's target"},
      {"sector", FeatureKind::Sector, "m",
       "a range sector's reading: the smallest clearance from the footprint's edge along its rays "
       "(parameters centre, cone_width, rays, range, nothing_seen)"},
      {"forward_speed", FeatureKind::ForwardSpeed, "m/s", "the measured forward speed (localisation noise)"},
      {"lateral_speed", FeatureKind::LateralSpeed, "m/s", "the measured lateral speed, > 0 to the left"},
      {"yaw_rate", FeatureKind::YawRate, "rad/s", "the measured yaw rate, > 0 counter-clockwise"},
      {"previous_output", FeatureKind::PreviousOutput, "",
       "a rulebase output's value at the previous navigation step (parameter output; 0 at the start; "
       "the command sent, for the speed and yaw-rate outputs)"},
  }};
  return kCatalogue;
}

std::string_view name_of(FeatureKind kind) {
  for (const FeatureInfo& info : feature_catalogue())
    if (info.kind == kind) return info.name;
  return "?";
}

std::string_view name_of(PlannerAlgorithm algorithm) {
  for (const auto& [name, value] : kAlgorithms)
    if (value == algorithm) return name;
  return "?";
}

SectorGeometry resolve(const SectorSpec& spec, const SectorGeometry& defaults) {
  SectorGeometry g = defaults;
  g.centre = spec.centre;
  if (spec.cone_width) g.cone_width = *spec.cone_width;
  if (spec.rays) g.rays = *spec.rays;
  if (spec.range) g.range = *spec.range;
  if (spec.nothing_seen) g.nothing_seen = *spec.nothing_seen;
  return g;
}

NavigatorLoad parse_navigator(std::string_view text, const std::string& file_name,
                              const std::filesystem::path& base_directory) {
  NavigatorLoad result;
  if (text.size() > kMaxNavigatorFileBytes) {
    result.diagnostics.push_back(common::file_error(
        file_name, "the navigator is " + std::to_string(text.size()) + " bytes, more than the limit of " +
                       std::to_string(kMaxNavigatorFileBytes)));
    return result;
  }
  auto parsed = common::detail::parse_json<Json>(text, file_name);
  if (!parsed.ok()) {
    result.diagnostics.push_back(std::move(*parsed.error));
    return result;
  }
  const Json& document = *parsed.document;
  Context context;
  NavigatorSpec spec;
  // (parse_json refuses a key given twice in an object: JSON would keep only the last.)
  if (!document.is_object()) {
    context.error("", "a navigator must be a JSON object, found " +
                          common::detail::describe_json_value(document, true));
  } else {
    Reader reader(document, "", context);
    reader("name", spec.name);
    reader("description", spec.description);
    reader("rulebase", spec.rulebase);
    if (const Json* inputs = reader.member("inputs", true)) {
      if (!inputs->is_object()) {
        context.error("/inputs", "expected an object {RULEBASE_INPUT: FEATURE, ...}, found " +
                                     common::detail::describe_json_value(*inputs, true));
      } else if (inputs->size() > kMaxFeatures) {
        context.error("/inputs", "too many inputs (" + std::to_string(inputs->size()) + "; at most " +
                                     std::to_string(kMaxFeatures) + ")");
      } else {
        for (const auto& [name, value] : inputs->items()) {
          FeatureSpec feature;
          feature.input = name;
          read_feature(value, common::json_pointer_join("/inputs", name), feature, context);
          spec.inputs.push_back(std::move(feature));
        }
      }
    }
    if (const Json* outputs = reader.member("outputs")) {
      if (!outputs->is_object()) {
        context.error("/outputs", "expected an object {\"speed\": OUTPUT, \"yaw_rate\": OUTPUT}, found " +
                                      common::detail::describe_json_value(*outputs, true));
      } else {
        Reader out(*outputs, "/outputs", context);
        out("speed", spec.outputs.speed);
        out("yaw_rate", spec.outputs.yaw_rate);
        out.finish();
      }
    }
    read_part(
        reader.member("scanner"), "/scanner", spec.scanner,
        [](Reader& r, ScannerSpec& s) { visit_scanner(r, s); }, context);
    if (const Json* layers = reader.member("layers")) {
      if (!layers->is_object()) {
        context.error("/layers",
                      "expected an object {\"map\": {...}, \"planner\": {...}, \"recovery\": {...}}, found " +
                          common::detail::describe_json_value(*layers, true));
      } else {
        Reader parts(*layers, "/layers", context);
        read_part(
            parts.member("map"), "/layers/map", spec.map, [](Reader& r, MapSpec& s) { visit_map(r, s); },
            context);
        read_part(
            parts.member("planner"), "/layers/planner", spec.planner,
            [](Reader& r, PlannerSpec& s) { visit_planner(r, s); }, context);
        read_part(
            parts.member("recovery"), "/layers/recovery", spec.recovery,
            [](Reader& r, RecoverySpec& s) { visit_recovery(r, s); }, context);
        parts.finish();
      }
    }
    reader.finish();
    if (context.errors.empty()) check_navigator(spec, context);
  }

  const common::JsonIndex positions(context.errors.empty() ? std::string_view() : text);
  for (const Pending& pending : context.errors) {
    const std::size_t offset = positions.nearest_offset(pending.locate, pending.member_name);
    result.diagnostics.push_back(common::diagnostic_at(text, file_name, offset, pending.message,
                                                       pending.json_path.empty() ? "/" : pending.json_path));
  }
  if (!result.diagnostics.empty()) return result;
  const std::filesystem::path base = base_directory.empty() ? std::filesystem::path(".") : base_directory;
  spec.rulebase = resolve_path(spec.rulebase, base);
  spec.file = file_name;
  spec.text = std::string(text);
  result.spec = std::move(spec);
  return result;
}

NavigatorLoad load_navigator(const std::filesystem::path& file) {
  common::TextFile read = common::read_text_file(file, kMaxNavigatorFileBytes, "navigator");
  if (!read.ok()) {
    NavigatorLoad result;
    result.diagnostics.push_back(std::move(*read.error));
    return result;
  }
  std::filesystem::path base = file.parent_path();
  if (base.empty()) base = ".";
  return parse_navigator(read.text, file.string(), base);
}

std::string to_json_text(const NavigatorSpec& spec, const std::filesystem::path& paths_relative_to) {
  Json document = Json::object();
  document["name"] = spec.name;
  document["description"] = spec.description;
  document["rulebase"] = relative_path(spec.rulebase, paths_relative_to);
  Json inputs = Json::object();
  for (const FeatureSpec& f : spec.inputs) {
    Json feature = Json::object();
    feature["feature"] = std::string(name_of(f.kind));
    feature["clamp"] = f.clamp;
    if (f.kind == FeatureKind::Sector) {
      Writer writer(feature);
      SectorSpec copy = f.sector;
      visit_sector(writer, copy);
    }
    if (f.kind == FeatureKind::PreviousOutput) feature["output"] = f.output;
    inputs[f.input] = feature;
  }
  document["inputs"] = inputs;
  document["outputs"] = {{"speed", spec.outputs.speed}, {"yaw_rate", spec.outputs.yaw_rate}};
  auto part = [](const auto& value, auto visit) {
    Json object = Json::object();
    Writer writer(object);
    auto copy = value;
    visit(writer, copy);
    return object;
  };
  document["scanner"] = part(spec.scanner, [](Writer& w, ScannerSpec& s) { visit_scanner(w, s); });
  Json layers = Json::object();
  layers["map"] = part(spec.map, [](Writer& w, MapSpec& s) { visit_map(w, s); });
  layers["planner"] = part(spec.planner, [](Writer& w, PlannerSpec& s) { visit_planner(w, s); });
  layers["recovery"] = part(spec.recovery, [](Writer& w, RecoverySpec& s) { visit_recovery(w, s); });
  document["layers"] = layers;
  return document.dump(2) + "\n";
}

NavigatorSpec paper_navigator() {
  NavigatorSpec spec;
  spec.name = "paper";
  spec.description =
      "The navigator of Rodic & Mester (2013), Sec. 3: the target's bearing, four range sectors "
      "(front, back, right, left) and the measured forward speed; reactive, no layers.";
  auto add = [&](std::string input, FeatureKind kind) {
    FeatureSpec f;
    f.input = std::move(input);
    f.kind = kind;
    spec.inputs.push_back(std::move(f));
    return &spec.inputs.back();
  };
  add("course", FeatureKind::GoalBearing);
  const std::pair<const char*, double> sectors[] = {{"proximityFwd", 0.0},
                                                    {"proximityBck", kPi},
                                                    {"proximityRgt", -0.5 * kPi},
                                                    {"proximityLft", 0.5 * kPi}};
  for (const auto& [input, centre] : sectors) add(input, FeatureKind::Sector)->sector.centre = centre;
  add("motion", FeatureKind::ForwardSpeed);
  return spec;
}

// ---------------------------------------------------------------------------------------------
// Binding

NavigatorBind bind_navigator(const NavigatorSpec& spec, const fuzzy::EngineModel& model,
                             const std::string& rulebase_name) {
  NavigatorBind result;
  Context context;
  Navigator n;
  n.spec = spec;
  n.rulebase_name = rulebase_name;
  for (const auto& v : model.inputs) n.input_names.push_back(v.name);
  for (const auto& v : model.outputs) n.output_names.push_back(v.name);
  auto list = [](const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
    return text.empty() ? std::string("none") : text;
  };
  auto find = [](const std::vector<std::string>& names,
                 const std::string& name) -> std::optional<std::size_t> {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) return std::nullopt;
    return static_cast<std::size_t>(it - names.begin());
  };
  std::vector<bool> covered(model.inputs.size(), false);
  for (const FeatureSpec& f : spec.inputs) {
    const std::string path = common::json_pointer_join("/inputs", f.input);
    const std::optional<std::size_t> input = find(n.input_names, f.input);
    if (!input) {
      std::string message = "the rulebase " + rulebase_name + " has no input \"" + f.input +
                            "\" (its inputs: " + list(n.input_names) + ")";
      const std::string suggestion =
          common::closest_name(f.input, std::span<const std::string>(n.input_names));
      if (!suggestion.empty()) message += "; did you mean \"" + suggestion + "\"?";
      context.error_at_name(path, message);
      continue;
    }
    covered[*input] = true;
    BoundFeature b;
    b.kind = f.kind;
    b.input = *input;
    b.minimum = model.inputs[*input].minimum;
    b.maximum = model.inputs[*input].maximum;
    b.clamp = f.clamp;
    if (f.kind == FeatureKind::Sector) {
      b.sector = n.sectors.size();
      n.sectors.push_back(f.sector);
    }
    if (f.kind == FeatureKind::PreviousOutput) {
      const std::optional<std::size_t> output = find(n.output_names, f.output);
      if (!output) {
        context.error(common::json_pointer_join(path, "output"),
                      "the rulebase " + rulebase_name + " has no output \"" + f.output +
                          "\" (its outputs: " + list(n.output_names) + ")");
        continue;
      }
      b.output = *output;
    }
    n.features.push_back(b);
  }
  for (std::size_t i = 0; i < covered.size(); ++i)
    if (!covered[i])
      context.error("/inputs", "the rulebase " + rulebase_name + " has an input \"" + n.input_names[i] +
                                   "\" that no feature computes: add \"" + n.input_names[i] +
                                   "\": {\"feature\": ...} to /inputs (features: goal_bearing, sector, "
                                   "forward_speed, ...; docs/navigation.md)");
  auto output = [&](const std::string& name, const char* member, std::size_t& index) {
    if (const auto found = find(n.output_names, name)) {
      index = *found;
      return;
    }
    context.error(std::string("/outputs/") + member,
                  "the rulebase " + rulebase_name + " has no output \"" + name + "\" for the " +
                      (std::string_view(member) == "speed" ? "speed" : "yaw-rate") +
                      " command (its outputs: " + list(n.output_names) + ")");
  };
  output(spec.outputs.speed, "speed", n.speed_output);
  output(spec.outputs.yaw_rate, "yaw_rate", n.yaw_rate_output);

  // Positioned in the navigator's text (a built-in navigator has none: no position).
  const common::JsonIndex positions(context.errors.empty() ? std::string_view()
                                                           : std::string_view(spec.text));
  for (const Pending& pending : context.errors) {
    if (spec.text.empty()) {
      common::Diagnostic d =
          common::file_error(spec.file.empty() ? std::string("navigator") : spec.file, pending.message);
      d.json_path = pending.json_path;
      result.diagnostics.push_back(std::move(d));
      continue;
    }
    const std::size_t offset = positions.nearest_offset(pending.locate, pending.member_name);
    result.diagnostics.push_back(
        common::diagnostic_at(spec.text, spec.file, offset, pending.message, pending.json_path));
  }
  if (result.diagnostics.empty()) result.navigator = std::move(n);
  return result;
}

}  // namespace fuzzynav::nav
