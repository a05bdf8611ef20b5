// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav generate KIND --seed S [settings] -o FILE.json: one seeded benchmark world (maze, barn,
// room) as a scenario file, with its optimal path length in metadata (docs/benchmarks.md).
#include <CLI/App.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "dsl/diagnostic.hpp"
#include "report/html_report.hpp"
#include "report/map.hpp"
#include "sim/generate_world.hpp"
#include "sim/output.hpp"
#include "vehicle/params_json.hpp"

namespace fuzzynav::app {
namespace {

struct GenerateOptions {
  std::string kind;
  std::uint64_t seed = 0;
  std::map<std::string, std::optional<double>> settings;  // every setting name of every kind
  std::string out;
  std::string rulebase;
  std::string vehicle;
  std::string svg;
};

std::string flag_of(std::string_view name) {
  std::string flag = "--";
  for (char c : name) flag += c == '_' ? '-' : c;
  return flag;
}

int run_generate(const GenerateOptions& o) {
  check_distinct_outputs({{"-o", o.out}, {"--svg", o.svg}});
  const std::optional<sim::GeneratorKind> kind = sim::generator_kind(o.kind);
  if (!kind) throw UsageError{"KIND must be one of maze, barn, room; got '" + o.kind + "'"};
  sim::GeneratorRequest request;
  request.kind = *kind;
  request.seed = o.seed;
  for (const auto& [name, value] : o.settings) {
    if (!value) continue;
    if (const auto error = sim::setting_error(*kind, name, *value))
      throw UsageError{flag_of(name) + ": " + *error};
    request.settings.emplace_back(name, *value);
  }
  // Settings that conflict (--min-size above --max-size) are the command line's own error.
  if (const auto conflict = sim::settings_conflict(*kind, request.settings)) throw UsageError{*conflict};
  vehicle::Params params = vehicle::table_a1();
  if (!o.vehicle.empty()) {
    const vehicle::ParamsLoad load = vehicle::load_params_file(o.vehicle);
    std::cerr << dsl::format(load.diagnostics);
    if (!load.ok()) return kFailure;
    params = *load.params;
  }
  request.footprint = {params.footprint.front, params.footprint.rear, params.footprint.half_width};

  sim::GeneratedWorld world;
  try {
    world = sim::generate_world(request);
  } catch (const sim::GeneratorError& e) {
    std::cerr << "fuzzynav generate: error: " << e.what() << "\n";
    return kFailure;
  }
  world.scenario.rulebase = absolute_path(o.rulebase);
  world.scenario.vehicle = absolute_path(o.vehicle);

  const bool to_stdout = o.out == "-";
  const std::filesystem::path out(o.out);
  const std::filesystem::path folder = to_stdout ? std::filesystem::current_path() : out.parent_path();
  const std::string text =
      sim::to_json_text(world.scenario, folder.empty() ? std::filesystem::path(".") : folder);
  if (!o.svg.empty()) {
    report::MapOptions options;
    options.title = world.scenario.name + ": optimal path " +
                    report::format_number(world.optimal_path_length_m, 2) + " m";
    options.footprint = request.footprint;
    const std::vector<report::MapTrace> traces{{"optimal path", "#2ca02c", world.optimal_path, 1.5, true}};
    write_output(o.svg, report::map_svg(world.scenario, traces, options));  // "-": stdout
  }
  if (to_stdout) {
    std::cout << text;
    return kSuccess;
  }
  sim::write_file_atomic(out, text);
  // The summary goes to stdout unless the map went there.
  std::FILE* summary = o.svg == "-" ? stderr : stdout;
  std::fprintf(summary, "generated %s: %s\n", out.string().c_str(), world.scenario.description.c_str());
  std::fprintf(summary, "optimal path %.3f m, time limit %.0f s, %d attempt%s\n", world.optimal_path_length_m,
               world.scenario.timing.time_limit, world.attempts, world.attempts == 1 ? "" : "s");
  return kSuccess;
}

std::string settings_help() {
  std::string text = "Settings by KIND (flag, default, unit):\n";
  for (const auto& [name, kind] : sim::generator_names()) {
    text += "  " + std::string(name) + ":";
    for (const sim::GeneratorSetting& s : sim::generator_settings(kind)) {
      text += " " + flag_of(s.name) + " " + number_text(s.default_value) +
              (s.unit.empty() ? "" : " " + std::string(s.unit)) + ";";
    }
    text += "\n";
  }
  return text;
}

const CommandRegistration registration{Command{
    "generate", "Generate a seeded benchmark world (maze, barn, room) as a scenario file", 60,
    [](CLI::App& sub) -> Runner {
      auto o = std::make_shared<GenerateOptions>();
      sub.add_option("kind", o->kind, "maze, barn or room")->required();
      sub.add_option("--seed", o->seed, "Seed (a whole number >= 0): the same seed gives the same world")
          ->check(whole_number())
          ->required();
      add_output_option(sub, o->out, "Scenario file to write (- for stdout)")->required();
      sub.add_option("--rulebase", o->rulebase,
                     "Rulebase the scenario names (default: none; run it with --rulebase)");
      sub.add_option(
          "--vehicle", o->vehicle,
          "Vehicle file: its footprint sizes the checks, and the scenario names it (default: Table A1)");
      sub.add_option("--svg", o->svg,
                     "Also write a map of the world with its optimal path (SVG; - for stdout)");
      for (const auto& [name, kind] : sim::generator_names())
        for (const sim::GeneratorSetting& s : sim::generator_settings(kind)) {
          const std::string key(s.name);
          if (o->settings.count(key)) continue;  // shared by several kinds
          o->settings[key] = std::nullopt;
          sub.add_option(flag_of(s.name), o->settings[key], std::string(s.help));
        }
      sub.footer(settings_help());
      return [o] { return run_generate(*o); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
