// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark suites (scenarios/suites/*.json, docs/benchmarks.md, schema docs/suite.schema.json):
// groups of generated worlds (a generator, its settings, a list of seeds) and scenario files,
// each group with a difficulty label, plus the defaults of `fuzzynav bench` (rulebase, vehicle,
// controllers, friction values, the score's nominal speed). The reader reports every error with
// the file, line, column and JSON path, like the scenario reader.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dsl/diagnostic.hpp"
#include "sim/generate_world.hpp"
#include "sim/scenario.hpp"

namespace fuzzynav::sim {

// Limits of the reader (issue 10: a hostile suite is refused, not expanded until memory runs out).
inline constexpr std::size_t kMaxSuiteFileBytes = 16u << 20;  // 16 MiB
inline constexpr std::size_t kMaxSuiteWorlds = 100'000;       // over all groups
inline constexpr std::size_t kMaxSuiteNameLength = 100;

struct SuiteGroup {
  std::string name;                        // [A-Za-z0-9_.-]+, unique in the suite
  std::string difficulty = "unrated";      // the report's bucket
  std::optional<GeneratorKind> generator;  // generated worlds...
  std::vector<std::pair<std::string, double>> settings;
  std::vector<std::uint64_t> seeds;
  std::string scenario;   // ...or one scenario file (resolved against the suite's folder)
  std::string json_path;  // "/groups/<i>", for diagnostics about the group found later
};

struct Suite {
  std::string file;  // as given
  std::string name;  // default: the file's stem
  std::string description;
  std::string rulebase;   // resolved path; empty: the navigator's, else none (then `bench` needs --rulebase)
  std::string navigator;  // resolved path; empty: the paper's navigator (docs/navigation.md)
  std::string vehicle;    // resolved path; empty: the built-in Table A1 parameters
  std::vector<std::string> controllers{"kinematic", "dynamic"};
  std::vector<double> mu{0.75, 0.45};
  double nominal_speed = kNominalSpeed;  // m/s, t_opt = optimal path length / nominal_speed
  std::vector<SuiteGroup> groups;
  std::string text;  // the file's contents (for the fingerprint of a bench run)

  std::size_t world_count() const;
};

struct SuiteLoad {
  std::optional<Suite> suite;
  std::vector<dsl::Diagnostic> diagnostics;
};

SuiteLoad load_suite(const std::filesystem::path& file);
// `file_name` names the text in diagnostics; relative paths resolve against `base_directory`.
SuiteLoad parse_suite(std::string_view text, const std::string& file_name,
                      const std::filesystem::path& base_directory = {});

// One world of a suite, ready to run.
struct SuiteWorld {
  std::string id;         // "<group>/<seed>" or "<group>" for a scenario file
  std::size_t index = 0;  // position in the suite (groups in order, seeds in order)
  std::string group;
  std::string difficulty;
  std::string generator;  // "maze", "barn", "room", or "file"
  std::optional<std::uint64_t> seed;
  Scenario scenario;
  std::vector<Vec2> optimal_path;
  double optimal_path_length_m = 0.0;
};

// The ids of a suite's worlds, in order, without generating them.
std::vector<std::string> suite_world_ids(const Suite& suite);

struct SuiteWorlds {
  std::vector<SuiteWorld> worlds;            // in suite order
  std::vector<dsl::Diagnostic> diagnostics;  // e.g. a seed whose world cannot be generated
};

// Generates or loads the worlds (only those whose id `wanted` accepts, when given), on up to
// `threads` threads; the result does not depend on the thread count. A generator failure names
// the suite file and the seed's JSON path; a scenario file's errors are its own diagnostics.
// Worlds are checked for the given footprint; a scenario file without a stored optimal path
// gets one computed (sim::optimal_path).
SuiteWorlds expand_suite(const Suite& suite, const Footprint& footprint, unsigned threads = 1,
                         const std::vector<std::string>* wanted = nullptr);

}  // namespace fuzzynav::sim
