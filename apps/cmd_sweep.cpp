// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav sweep SCENARIO (--set POINTERS=LIST | --scale POINTERS=LIST)... --out DIR: a metric's
// dependence on any parameter of the scenario, the vehicle file or the navigator, over the grid the options
// span (docs/benchmarks.md, "Sweeps"). The sweep itself is experiment::run_sweep.
#include <CLI/App.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <thread>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "experiment/sweep.hpp"
#include "experiment/usage_error.hpp"

namespace fuzzynav::app {
namespace {

struct SweepOptions {
  std::string scenario;
  std::vector<std::string> controllers;
  std::string mu;
  experiment::RunInputs inputs;
  unsigned jobs = 0;
  bool resume = false;
  std::string out;
  bool quiet = false;
  std::vector<std::pair<experiment::SweepMode, std::string>> options;  // in command-line order
};

int run_sweep(const SweepOptions& o) {
  experiment::SweepRequest request;
  try {
    for (const auto& [mode, text] : o.options)
      request.options.push_back(experiment::parse_sweep_option(text, mode));
    if (request.options.empty())
      throw UsageError{
          "give at least one --set POINTERS=LIST or --scale POINTERS=LIST (e.g. --set /ground/mu=0.3,0.6)"};
    experiment::check_sweep_options(request.options);
    for (const std::string& c : o.controllers)
      if (!experiment::controller_kind(c))
        throw UsageError{"--controllers takes kinematic and/or dynamic, got '" + c + "'"};
    if (!o.mu.empty()) {
      const experiment::SweepList list = experiment::parse_sweep_list(o.mu, true, "--mu");
      for (const experiment::SweepValue& v : list.values) {
        check_mu(std::get<double>(v));
        if (std::find(request.mu.begin(), request.mu.end(), std::get<double>(v)) != request.mu.end())
          throw UsageError{"--mu lists " + experiment::value_text(v) + " twice"};
        request.mu.push_back(std::get<double>(v));
      }
      request.mu_log = list.log;
    }
  } catch (const experiment::UsageError& e) {
    throw UsageError{e.what()};
  }
  if (!o.inputs.engine.empty()) check_engine(o.inputs.engine);
  if (!o.inputs.integrator.empty()) check_integrator(o.inputs.integrator);
  request.scenario = o.scenario;
  request.controllers = o.controllers;
  request.inputs = o.inputs;
  request.jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  request.resume = o.resume;
  request.out = o.out;
  request.quiet = o.quiet;
  std::optional<experiment::SweepOutcome> outcome;
  try {
    outcome = experiment::run_sweep(request, std::cerr);
  } catch (const experiment::UsageError& e) {
    throw UsageError{e.what()};
  }
  if (!outcome) return kFailure;
  const std::filesystem::path out(o.out);
  std::printf("sweep: %s, %zu points, %zu runs (%zu new) in %.1f s on %u threads\n", o.scenario.c_str(),
              outcome->points, outcome->records.size(), outcome->new_runs, outcome->seconds,
              outcome->threads);
  std::size_t successes = 0;
  for (const auto& r : outcome->records) successes += r.success;
  std::printf("%zu of %zu runs succeeded (goal reached without a collision)\n", successes,
              outcome->records.size());
  std::printf("runs: %s\nsummary: %s\nreport: %s\n", (out / "runs.jsonl").string().c_str(),
              (out / "summary.csv").string().c_str(), (out / "report.html").string().c_str());
  return kSuccess;
}

const CommandRegistration registration{Command{
    "sweep",
    "Run a scenario over a grid of parameter values (--set/--scale JSON pointers): records, CSV, report", 63,
    [](CLI::App& sub) -> Runner {
      auto o = std::make_shared<SweepOptions>();
      sub.add_option("scenario", o->scenario, "Scenario file (JSON, docs/scenario-format.md)")->required();
      auto* set =
          sub.add_option(
                 "--set",
                 "POINTERS=LIST: give the pointers (comma-separated JSON pointers into "
                 "the resolved scenario, or vehicle:/... into the vehicle file, navigator:/... into the "
                 "resolved navigator) each value of LIST "
                 "(v1,v2,... or A:B:N or A:B:N:log); repeatable")
              ->type_name("POINTERS=LIST")
              ->expected(1);
      auto* scale = sub.add_option("--scale",
                                   "POINTERS=LIST: multiply each pointer's own value by each factor of "
                                   "LIST; repeatable (options span a grid)")
                        ->type_name("POINTERS=LIST")
                        ->expected(1);
      set->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
      scale->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
      sub.add_option("--controllers", o->controllers,
                     "Controllers, comma-separated (default: kinematic,dynamic)")
          ->delimiter(',');
      sub.add_option("--mu", o->mu,
                     "Floor friction values in " + mu_range_text() +
                         " (LIST: v1,v2 or A:B:N[:log]; default: each point's own floor)");
      sub.add_option("--rulebase", o->inputs.rulebase,
                     "Rulebase file (default: the navigator's given by --navigator, else the scenario's)");
      sub.add_option("--navigator", o->inputs.navigator,
                     "Navigator file (docs/navigation.md; default: the scenario's, else the paper's)");
      sub.add_option("--vehicle", o->inputs.vehicle, "Vehicle file (default: the scenario's, else Table A1)");
      sub.add_option("--engine", o->inputs.engine,
                     "Fuzzy engine: native or fuzzylite (default: the scenario's)");
      sub.add_option("--integrator", o->inputs.integrator, integrator_help() + " (default: the scenario's)");
      sub.add_option("--jobs", o->jobs, "Threads 1 to 1024 (default: all cores)")
          ->check(whole_number())
          ->check(CLI::Range(1u, 1024u));
      sub.add_flag("--resume", o->resume, "Continue DIR/runs.jsonl: skip the runs already in it");
      add_output_option(sub, o->out, "Output directory: runs.jsonl, summary.csv, report.html, sweep.json")
          ->required();
      sub.add_flag("--quiet", o->quiet, "No progress on stderr");
      // --set and --scale in the order given: the grid's axes are the options in that order.
      sub.final_callback([o, set, scale, &sub] {
        o->options.clear();
        std::size_t next_set = 0, next_scale = 0;
        const std::vector<std::string> sets = set->results(), scales = scale->results();
        for (const CLI::Option* option : sub.parse_order()) {
          if (option == set && next_set < sets.size())
            o->options.emplace_back(experiment::SweepMode::Set, sets[next_set++]);
          else if (option == scale && next_scale < scales.size())
            o->options.emplace_back(experiment::SweepMode::Scale, scales[next_scale++]);
        }
      });
      return [o] { return run_sweep(*o); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
