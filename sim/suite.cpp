// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/suite.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "common/detail/json.hpp"
#include "common/json.hpp"
#include "common/limits.hpp"
#include "common/text_file.hpp"
#include "sim/world.hpp"

namespace fuzzynav::sim {
namespace {

using Json = nlohmann::ordered_json;

struct Pending {
  std::string json_path;
  std::string locate;  // the pointer to find in the text (the parent object for a missing member)
  bool member_name = false;
  std::string message;
};

class Reader {
 public:
  std::vector<Pending> errors;

  void error(const std::string& path, std::string message) {
    errors.push_back({path, path, false, std::move(message)});
  }

  // Reports members of `object` not in `known` (with a suggestion for a misspelling).
  void unknown_members(const Json& object, const std::string& path, std::vector<std::string> known) {
    for (const auto& [key, unused] : object.items()) {
      (void)unused;
      if (key == "$schema" || std::find(known.begin(), known.end(), key) != known.end()) continue;
      std::string message = "unknown member \"" + key + "\"";
      const std::string suggestion = dsl::closest_name(key, std::span<const std::string>(known));
      if (!suggestion.empty()) message += "; did you mean \"" + suggestion + "\"?";
      errors.push_back(
          {common::json_pointer_join(path, key), common::json_pointer_join(path, key), true, message});
    }
  }

  const Json* member(const Json& object, const std::string& path, std::string_view key, bool required) {
    const auto found = object.find(std::string(key));
    if (found != object.end()) return &*found;
    if (required)
      errors.push_back(
          {common::json_pointer_join(path, key), path, false, "missing member \"" + std::string(key) + "\""});
    return nullptr;
  }

  bool string(const Json& node, const std::string& path, std::string& out) {
    if (!node.is_string()) {
      error(path, "expected a string, found " + common::detail::describe_json_value(node, true));
      return false;
    }
    out = node.get<std::string>();
    return true;
  }

  bool name(const Json& node, const std::string& path, std::string& out) {
    if (!string(node, path, out)) return false;
    const bool valid =
        !out.empty() && out.size() <= kMaxSuiteNameLength && std::all_of(out.begin(), out.end(), [](char c) {
          return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                 c == '-' || c == '.';
        });
    if (!valid) {
      error(path, "a name must be 1-" + std::to_string(kMaxSuiteNameLength) +
                      " letters, digits, '_', '-' or '.', found \"" + out + "\"");
      return false;
    }
    return true;
  }
};

std::string resolve_path(const std::string& written, const std::filesystem::path& base) {
  if (written.empty()) return written;
  std::filesystem::path path(written);
  if (path.is_relative()) path = base / path;
  std::error_code error;
  const std::filesystem::path absolute = std::filesystem::absolute(path, error);
  return (error ? path : absolute).lexically_normal().string();
}

void read_seeds(const Json& node, const std::string& path, SuiteGroup& group, Reader& r) {
  if (node.is_array()) {
    if (node.empty()) return r.error(path, "a group needs at least one seed");
    if (node.size() > kMaxSuiteWorlds)
      return r.error(path, "too many seeds (" + std::to_string(node.size()) + "; at most " +
                               std::to_string(kMaxSuiteWorlds) + ")");
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (!node[i].is_number_unsigned()) {
        r.error(common::json_pointer_join(path, i), "expected a seed (a whole number >= 0), found " +
                                                        common::detail::describe_json_value(node[i], true));
        continue;
      }
      const std::uint64_t seed = node[i].get<std::uint64_t>();
      if (std::find(group.seeds.begin(), group.seeds.end(), seed) != group.seeds.end()) {
        r.error(common::json_pointer_join(path, i), "seed " + std::to_string(seed) + " is listed twice");
        continue;
      }
      group.seeds.push_back(seed);
    }
    return;
  }
  if (!node.is_object())
    return r.error(path, "expected a list of seeds or {\"first\": S, \"count\": N}, found " +
                             common::detail::describe_json_value(node, true));
  r.unknown_members(node, path, {"first", "count"});
  const Json* first = r.member(node, path, "first", true);
  const Json* count = r.member(node, path, "count", true);
  if (!first || !count) return;
  if (!first->is_number_unsigned())
    return r.error(
        common::json_pointer_join(path, "first"),
        "expected a whole number >= 0, found " + common::detail::describe_json_value(*first, true));
  if (!count->is_number_unsigned() || count->get<std::uint64_t>() < 1 ||
      count->get<std::uint64_t>() > kMaxSuiteWorlds)
    return r.error(common::json_pointer_join(path, "count"),
                   "expected a whole number in [1, " + std::to_string(kMaxSuiteWorlds) + "], found " +
                       common::detail::describe_json_value(*count, true));
  const std::uint64_t from = first->get<std::uint64_t>(), n = count->get<std::uint64_t>();
  if (from > UINT64_MAX - (n - 1)) return r.error(path, "the seeds run past the largest seed (2^64 - 1)");
  for (std::uint64_t k = 0; k < n; ++k) group.seeds.push_back(from + k);
}

void read_group(const Json& node, const std::string& path, const std::filesystem::path& base, Suite& suite,
                Reader& r) {
  if (!node.is_object())
    return r.error(path,
                   "expected a group (an object), found " + common::detail::describe_json_value(node, true));
  SuiteGroup group;
  group.json_path = path;
  r.unknown_members(node, path, {"name", "difficulty", "generator", "settings", "seeds", "scenario"});
  if (const Json* name = r.member(node, path, "name", true)) {
    if (r.name(*name, common::json_pointer_join(path, "name"), group.name)) {
      for (const SuiteGroup& other : suite.groups)
        if (other.name == group.name)
          r.error(common::json_pointer_join(path, "name"),
                  "another group is also named \"" + group.name + "\"");
    }
  }
  if (const Json* difficulty = r.member(node, path, "difficulty", false))
    r.name(*difficulty, common::json_pointer_join(path, "difficulty"), group.difficulty);
  const Json* generator = r.member(node, path, "generator", false);
  const Json* scenario = r.member(node, path, "scenario", false);
  if ((generator != nullptr) == (scenario != nullptr)) {
    r.error(path, "a group has either \"generator\" (with \"seeds\") or \"scenario\" (a file), not " +
                      std::string(generator ? "both" : "neither"));
    suite.groups.push_back(std::move(group));
    return;
  }
  if (scenario) {
    for (const char* key : {"settings", "seeds"})
      if (node.contains(key))
        r.errors.push_back(
            {common::json_pointer_join(path, key), common::json_pointer_join(path, key), true,
             "\"" + std::string(key) + "\" belongs to generated groups, not to a scenario file"});
    std::string file;
    if (r.string(*scenario, common::json_pointer_join(path, "scenario"), file)) {
      if (file.empty())
        r.error(common::json_pointer_join(path, "scenario"),
                "expected a scenario file's path, found an empty string");
      else
        group.scenario = resolve_path(file, base);
    }
    suite.groups.push_back(std::move(group));
    return;
  }
  std::string kind_name;
  if (r.string(*generator, common::json_pointer_join(path, "generator"), kind_name)) {
    group.generator = generator_kind(kind_name);
    if (!group.generator) {
      std::vector<std::string> names;
      for (const auto& [n, kind] : generator_names()) names.emplace_back(n);
      std::string message =
          "unknown generator \"" + kind_name + "\": expected one of \"maze\", \"barn\", \"room\"";
      const std::string suggestion = dsl::closest_name(kind_name, std::span<const std::string>(names));
      if (!suggestion.empty()) message += "; did you mean \"" + suggestion + "\"?";
      r.error(common::json_pointer_join(path, "generator"), message);
    }
  }
  if (const Json* settings = r.member(node, path, "settings", false)) {
    const std::string settings_path = common::json_pointer_join(path, "settings");
    if (!settings->is_object()) {
      r.error(settings_path, "expected an object of generator settings, found " +
                                 common::detail::describe_json_value(*settings, true));
    } else if (group.generator) {
      std::vector<std::string> known;
      for (const GeneratorSetting& s : generator_settings(*group.generator)) known.emplace_back(s.name);
      for (const auto& [key, value] : settings->items()) {
        const std::string setting_path = common::json_pointer_join(settings_path, key);
        if (std::find(known.begin(), known.end(), key) == known.end()) {
          std::string message = "the " + kind_name + " generator has no setting \"" + key + "\"";
          const std::string suggestion = dsl::closest_name(key, std::span<const std::string>(known));
          if (!suggestion.empty()) message += "; did you mean \"" + suggestion + "\"?";
          r.errors.push_back({setting_path, setting_path, true, message});
          continue;
        }
        if (!value.is_number()) {
          r.error(setting_path,
                  "expected a number, found " + common::detail::describe_json_value(value, true));
          continue;
        }
        const double number = value.get<double>();
        if (const auto problem = setting_error(*group.generator, key, number)) {
          r.error(setting_path, *problem);
          continue;
        }
        group.settings.emplace_back(key, number);
      }
      if (const auto conflict = settings_conflict(*group.generator, group.settings))
        r.error(settings_path, *conflict);
    }
  }
  if (const Json* seeds = r.member(node, path, "seeds", true))
    read_seeds(*seeds, common::json_pointer_join(path, "seeds"), group, r);
  suite.groups.push_back(std::move(group));
}

template <class T, class Check>
void read_list(const Json& node, const std::string& path, std::vector<T>& out, Reader& r, Check check) {
  if (!node.is_array())
    return r.error(path, "expected an array, found " + common::detail::describe_json_value(node, true));
  if (node.empty()) return r.error(path, "expected at least one value");
  if (node.size() > 100) return r.error(path, "too many values (at most 100)");
  std::vector<T> values;
  for (std::size_t i = 0; i < node.size(); ++i) {
    std::optional<T> value = check(node[i], common::json_pointer_join(path, i));
    if (!value) continue;
    if (std::find(values.begin(), values.end(), *value) != values.end()) {
      r.error(common::json_pointer_join(path, i), "listed twice");
      continue;
    }
    values.push_back(*value);
  }
  out = std::move(values);
}

// One set of limits (docs/architecture.md): a suite is a hand-written text file like the others.
static_assert(kMaxSuiteFileBytes == common::kMaxTextFileBytes);
static_assert(kMaxNestingDepth == common::kMaxJsonDepth);

}  // namespace

std::size_t Suite::world_count() const {
  std::size_t count = 0;
  for (const SuiteGroup& g : groups) count += g.generator ? g.seeds.size() : 1;
  return count;
}

SuiteLoad parse_suite(std::string_view text, const std::string& file_name,
                      const std::filesystem::path& base_directory) {
  SuiteLoad result;
  auto whole_file_error = [&](std::string message) {
    dsl::Diagnostic d;
    d.file = file_name;
    d.message = std::move(message);
    result.diagnostics.push_back(std::move(d));
    return result;
  };
  if (text.size() > kMaxSuiteFileBytes)
    return whole_file_error("the suite file is " + std::to_string(text.size()) +
                            " bytes, more than the limit of " + std::to_string(kMaxSuiteFileBytes));
  auto parsed = common::detail::parse_json<Json>(text, file_name, kMaxNestingDepth);
  if (!parsed.ok()) {
    result.diagnostics.push_back(std::move(*parsed.error));
    return result;
  }
  const Json& document = *parsed.document;

  Reader r;
  Suite suite;
  suite.file = file_name;
  suite.name = std::filesystem::path(file_name).stem().string();
  suite.text = std::string(text);
  if (!document.is_object()) {
    r.error("",
            "a suite must be a JSON object, found " + common::detail::describe_json_value(document, true));
  } else {
    r.unknown_members(document, "",
                      {"name", "description", "rulebase", "navigator", "vehicle", "controllers", "mu",
                       "nominal_speed", "groups"});
    if (const Json* name = r.member(document, "", "name", false)) r.name(*name, "/name", suite.name);
    if (const Json* description = r.member(document, "", "description", false))
      r.string(*description, "/description", suite.description);
    for (const auto& [key, target] : {std::pair<const char*, std::string*>{"rulebase", &suite.rulebase},
                                      std::pair<const char*, std::string*>{"navigator", &suite.navigator},
                                      std::pair<const char*, std::string*>{"vehicle", &suite.vehicle}}) {
      std::string written;
      if (const Json* node = r.member(document, "", key, false))
        if (r.string(*node, std::string("/") + key, written)) *target = resolve_path(written, base_directory);
    }
    if (const Json* controllers = r.member(document, "", "controllers", false))
      read_list(*controllers, "/controllers", suite.controllers, r,
                [&](const Json& node, const std::string& path) -> std::optional<std::string> {
                  std::string name;
                  if (!r.string(node, path, name)) return std::nullopt;
                  for (const auto& [n, kind] : controller_names())
                    if (n == name) return name;
                  r.error(path, "unknown controller \"" + name + "\": expected \"kinematic\" or \"dynamic\"");
                  return std::nullopt;
                });
    if (const Json* mu = r.member(document, "", "mu", false))
      read_list(*mu, "/mu", suite.mu, r,
                [&](const Json& node, const std::string& path) -> std::optional<double> {
                  if (!node.is_number() || !(node.get<double>() > 0.0 && node.get<double>() <= 2.0)) {
                    r.error(path, "expected a friction coefficient in (0, 2], found " +
                                      common::detail::describe_json_value(node, true));
                    return std::nullopt;
                  }
                  return node.get<double>();
                });
    if (const Json* speed = r.member(document, "", "nominal_speed", false)) {
      if (!speed->is_number() || !(speed->get<double>() > 0.0 && speed->get<double>() <= 10.0))
        r.error("/nominal_speed", "expected a speed in (0, 10] m/s, found " +
                                      common::detail::describe_json_value(*speed, true));
      else
        suite.nominal_speed = speed->get<double>();
    }
    if (const Json* groups = r.member(document, "", "groups", true)) {
      if (!groups->is_array()) {
        r.error("/groups",
                "expected an array of groups, found " + common::detail::describe_json_value(*groups, true));
      } else if (groups->empty()) {
        r.error("/groups", "a suite needs at least one group");
      } else if (groups->size() > kMaxSuiteWorlds) {
        r.error("/groups", "too many groups (at most " + std::to_string(kMaxSuiteWorlds) + ")");
      } else {
        for (std::size_t i = 0; i < groups->size(); ++i)
          read_group((*groups)[i], common::json_pointer_join("/groups", i), base_directory, suite, r);
        if (r.errors.empty() && suite.world_count() > kMaxSuiteWorlds)
          r.error("/groups", "the suite holds " + std::to_string(suite.world_count()) + " worlds; at most " +
                                 std::to_string(kMaxSuiteWorlds));
      }
    }
  }

  const common::JsonIndex positions(r.errors.empty() ? std::string_view() : text);
  for (const Pending& p : r.errors)
    result.diagnostics.push_back(common::diagnostic_at(
        text, file_name, positions.nearest_offset(p.locate, p.member_name), p.message, p.json_path));
  if (r.errors.empty()) result.suite = std::move(suite);
  return result;
}

SuiteLoad load_suite(const std::filesystem::path& file) {
  common::TextFile read = common::read_text_file(file, kMaxSuiteFileBytes, "suite file");
  if (!read.ok()) {
    SuiteLoad result;
    result.diagnostics.push_back(std::move(*read.error));
    return result;
  }
  return parse_suite(read.text, file.string(), file.parent_path());
}

std::vector<std::string> suite_world_ids(const Suite& suite) {
  std::vector<std::string> ids;
  for (const SuiteGroup& g : suite.groups) {
    if (!g.generator) {
      ids.push_back(g.name);
      continue;
    }
    for (std::uint64_t seed : g.seeds) ids.push_back(g.name + "/" + std::to_string(seed));
  }
  return ids;
}

SuiteWorlds expand_suite(const Suite& suite, const Footprint& footprint, unsigned threads,
                         const std::vector<std::string>* wanted) {
  struct Job {
    const SuiteGroup* group;
    std::size_t seed_index;  // in group->seeds (generated groups)
    SuiteWorld world;
    std::vector<dsl::Diagnostic> diagnostics;
    bool ok = false;
  };
  std::vector<Job> jobs;
  std::size_t index = 0;
  for (const SuiteGroup& g : suite.groups) {
    const std::size_t count = g.generator ? g.seeds.size() : 1;
    for (std::size_t k = 0; k < count; ++k, ++index) {
      Job job{&g, k, {}, {}, false};
      job.world.index = index;
      job.world.group = g.name;
      job.world.difficulty = g.difficulty;
      job.world.generator = g.generator ? std::string(name_of(*g.generator)) : "file";
      job.world.id = g.generator ? g.name + "/" + std::to_string(g.seeds[k]) : g.name;
      if (g.generator) job.world.seed = g.seeds[k];
      if (wanted && std::find(wanted->begin(), wanted->end(), job.world.id) == wanted->end()) continue;
      jobs.push_back(std::move(job));
    }
  }

  const common::JsonIndex positions(suite.text);  // read from several threads: const
  auto diagnostic = [&](const std::string& json_path, std::string message) {
    dsl::Diagnostic d;
    d.file = suite.file;
    d.message = std::move(message);
    d.json_path = json_path;
    if (const auto offset = positions.value_offset(json_path)) {
      const dsl::SourcePosition position = dsl::position_of(suite.text, *offset);
      d.line = position.line;
      d.column = position.column;
      d.source_line = std::string(position.line_text);
    }
    return d;
  };

  auto build = [&](Job& job) {
    const SuiteGroup& g = *job.group;
    SuiteWorld& w = job.world;
    if (g.generator) {
      GeneratorRequest request;
      request.kind = *g.generator;
      request.seed = g.seeds[job.seed_index];
      request.settings = g.settings;
      request.footprint = footprint;
      try {
        GeneratedWorld generated = generate_world(request);
        w.scenario = std::move(generated.scenario);
        w.optimal_path = std::move(generated.optimal_path);
        w.optimal_path_length_m = generated.optimal_path_length_m;
        job.ok = true;
      } catch (const GeneratorError& e) {
        job.diagnostics.push_back(diagnostic(g.json_path + "/seeds", "world " + w.id + ": " + e.what()));
      }
    } else {
      ScenarioLoad load = load_scenario(g.scenario);
      job.diagnostics = std::move(load.diagnostics);
      if (!load.scenario) return;
      w.scenario = std::move(*load.scenario);
      {
        // As `run` refuses it: a start inside a solid, a target inside an obstacle.
        const World world(w.scenario);
        bool placed = true;
        for (const PlacementError& e : placement_errors(w.scenario, world, footprint)) {
          job.diagnostics.push_back(scenario_error_at(g.scenario, e.pointer, e.message));
          placed = false;
        }
        if (!placed) return;
      }
      if (const auto stored = stored_optimal_path_length(w.scenario)) {
        w.optimal_path_length_m = *stored;
        if (const auto path = optimal_path(w.scenario, footprint)) w.optimal_path = path->points;
        job.ok = true;
      } else if (const auto path = optimal_path(w.scenario, footprint)) {
        w.optimal_path = path->points;
        w.optimal_path_length_m = std::round(path->length_m * 1000.0) / 1000.0;
        job.ok = true;
      } else {
        job.diagnostics.push_back(diagnostic(
            g.json_path + "/scenario",
            "world " + w.id + ": the robot has no path from the start to the target in " + g.scenario));
      }
    }
    if (job.ok) {
      w.scenario.rulebase = suite.rulebase;
      w.scenario.navigator = suite.navigator;
      w.scenario.vehicle = suite.vehicle;
    }
  };

  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      try {
        build(jobs[i]);
      } catch (const std::exception& e) {  // e.g. a world too large for the planner's grid
        jobs[i].ok = false;
        jobs[i].diagnostics.push_back(
            diagnostic(jobs[i].group->json_path, "world " + jobs[i].world.id + ": " + e.what()));
      }
    }
  };
  const unsigned count = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(jobs.size())));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < count; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();

  SuiteWorlds result;
  for (Job& job : jobs) {
    for (dsl::Diagnostic& d : job.diagnostics) result.diagnostics.push_back(std::move(d));
    if (job.ok) result.worlds.push_back(std::move(job.world));
  }
  return result;
}

}  // namespace fuzzynav::sim
