// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav run: one closed-loop run of a scenario (sensors -> fuzzy navigator -> controller ->
// vehicle), writing DIR/metrics.json, DIR/trace.csv and DIR/scenario.json.
#include "apps/cmd_run.hpp"

#include <CLI/App.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "dsl/diagnostic.hpp"
#include "fuzzy_engine/engine.hpp"
#include "sim/output.hpp"
#include "sim/run_output.hpp"

namespace fuzzynav::app {

namespace {

// Fixed notation, in a bounded width: %e beyond a billion (a diverging run's figures).
std::string format_number(double value, const char* format) {
  char buffer[64];
  if (std::isfinite(value) && std::fabs(value) >= 1e9)
    std::snprintf(buffer, sizeof buffer, "%.3e", value);
  else
    std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

}  // namespace

void check_overrides(const RunOverrides& o) {
  if (!o.controller.empty()) {
    const auto names = sim::controller_names();
    if (std::none_of(names.begin(), names.end(),
                     [&](const auto& entry) { return entry.first == o.controller; }))
      throw UsageError{"--controller must be one of kinematic, dynamic; got '" + o.controller + "'"};
  }
  if (!o.engine.empty()) check_engine(o.engine);
  if (!o.integrator.empty()) check_integrator(o.integrator);
  if (o.mu) check_mu(*o.mu);
}

std::optional<sim::Scenario> load_resolved_scenario(const std::string& path, const RunOverrides& o,
                                                    std::ostream& err) {
  check_overrides(o);
  return experiment::load_resolved_scenario(path, o, err);
}

std::optional<PreparedRun> prepare_run(const std::string& scenario_path, const RunOverrides& o,
                                       std::ostream& err) {
  check_overrides(o);
  return experiment::prepare_run(scenario_path, o, err);
}

std::string outcome_line(const sim::Metrics& m) {
  std::string line(sim::name_of(m.end_reason));
  line += " at " + format_number(m.sim_time_s, "%.2f") + " s";
  if (m.end_reason == sim::EndReason::Diverged) line += " (variable " + m.diverged_variable + ")";
  line += ": path " + format_number(m.path_length_m, "%.2f") + " m, " + std::to_string(m.collisions) +
          (m.collisions == 1 ? " collision" : " collisions") + ", min clearance " +
          format_number(m.min_clearance_m, "%.3f") + " m";
  if (!m.reached_goal)
    line += ", " + format_number(m.final_distance_to_target_m, "%.2f") + " m from the target";
  return line;
}

namespace {

struct RunCommandOptions {
  std::string scenario;
  RunOverrides overrides;
  std::string out;
  bool dump_scenario = false;
  bool dump_navigator = false;
  bool require_goal = false;
};

int run_command(const RunCommandOptions& o) {
  if (o.dump_scenario) {
    const std::optional<sim::Scenario> scenario =
        app::load_resolved_scenario(o.scenario, o.overrides, std::cerr);
    if (!scenario) return kFailure;
    std::cout << sim::to_json_text(*scenario);
    return kSuccess;
  }
  if (o.out.empty() && !o.dump_navigator) throw UsageError{"--out DIR is required (or --dump-scenario)"};
  const std::optional<PreparedRun> prepared = app::prepare_run(o.scenario, o.overrides, std::cerr);
  if (!prepared) return kFailure;
  if (o.dump_navigator) {
    std::cout << nav::to_json_text(prepared->loaded.navigation->spec);
    return kSuccess;
  }

  sim::RunOptions options;
  options.regions = prepared->regions;
  const sim::RunResult result = sim::run(prepared->setup(), options);
  const std::filesystem::path out(o.out);
  sim::write_run_outputs(out, prepared->scenario, result, &prepared->loaded.navigation->spec);

  const sim::Metrics& m = result.metrics;
  std::printf("run: %s, navigator %s, rulebase %s, controller %s, engine %s\n", o.scenario.c_str(),
              m.navigator.c_str(), prepared->rulebase().path.c_str(), m.controller.c_str(), m.engine.c_str());
  std::printf("%s\n", outcome_line(m).c_str());
  if (prepared->loaded.navigation->has_layers())
    std::printf(
        "navigation: %ld replans (%.1f ms planning, %.1f ms mapping), %ld recoveries, %ld map cells known\n",
        m.replans, 1e3 * m.planning_cpu_s, 1e3 * m.mapping_cpu_s, m.recoveries, m.map_cells_known);
  std::printf("simulated %.2f s in %.1f ms (real-time factor %.0f; CPU time %.1f ms, %.0f times real time)\n",
              m.sim_time_s, 1e3 * m.wall_time_s, m.real_time_factor, 1e3 * m.cpu_time_s,
              m.cpu_time_s > 0.0 ? m.sim_time_s / m.cpu_time_s : 0.0);
  std::printf("wrote %s, %s, %s, %s\n", (out / "metrics.json").string().c_str(),
              (out / "trace.csv").string().c_str(), (out / "scenario.json").string().c_str(),
              (out / "navigator.json").string().c_str());
  if (o.require_goal && !m.reached_goal) {
    keep_outputs_on_failure();  // a complete run that failed the check: its files explain why
    std::fprintf(stderr, "fuzzynav run: error: the robot did not reach the goal (%s)\n",
                 std::string(sim::name_of(m.end_reason)).c_str());
    return kFailure;
  }
  return kSuccess;
}

const CommandRegistration registration{Command{
    "run",
    "Run a scenario in closed loop (sensors, fuzzy navigator, controller, vehicle) and write its metrics", 50,
    [](CLI::App& sub) -> Runner {
      auto o = std::make_shared<RunCommandOptions>();
      sub.add_option("scenario", o->scenario, "Scenario file (JSON, docs/scenario-format.md)")->required();
      sub.add_option("--controller", o->overrides.controller,
                     "kinematic or dynamic (default: the scenario's)");
      sub.add_option("--rulebase", o->overrides.rulebase,
                     "Rulebase file (default: the navigator's given by --navigator, else the scenario's)");
      sub.add_option("--navigator", o->overrides.navigator,
                     "Navigator file (docs/navigation.md; default: the scenario's, else the paper's)");
      sub.add_option("--vehicle", o->overrides.vehicle,
                     "Vehicle file (default: the scenario's, else Table A1)");
      sub.add_option("--mu", o->overrides.mu,
                     "Floor friction in " + mu_range_text() +
                         ": the floor gets M and every zone's mu is scaled by M / the floor's mu");
      sub.add_option(
          "--engine", o->overrides.engine,
          "Fuzzy engine: " + join_names(fuzzy::evaluator_backends()) + " (default: the scenario's)");
      sub.add_option("--integrator", o->overrides.integrator,
                     integrator_help() + " (default: the scenario's)");
      add_output_option(sub, o->out, "Output directory: metrics.json, trace.csv, scenario.json");
      sub.add_flag("--dump-scenario", o->dump_scenario,
                   "Print the resolved scenario (every default filled in, overrides applied) and exit");
      sub.add_flag("--dump-navigator", o->dump_navigator,
                   "Print the navigator the run would use (every default filled in) and exit");
      sub.add_flag("--require-goal", o->require_goal,
                   "Exit with status 1 when the robot does not reach the goal");
      return [o] { return run_command(*o); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
