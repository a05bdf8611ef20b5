// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav tune RULEBASE (--data DATA.csv | --suite SUITE.json) ... -o DIR: fit a rulebase's
// parameters to data or to closed-loop objectives over a benchmark suite (docs/tuning.md).
// fuzzynav tune RULEBASE --list-parameters: the tunable parameters, NAME VALUE LOWER UPPER.
// The work is the tune library's (tune/tune.hpp); this file parses options, loads the inputs
// the way `bench` loads them and prints.
#include <CLI/App.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "apps/rulebase_loader.hpp"
#include "dsl/rulebase.hpp"
#include "experiment/bench.hpp"
#include "experiment/records.hpp"
#include "report/html_report.hpp"
#include "tune/tune.hpp"

namespace fuzzynav::app {
namespace {

struct TuneOptions {
  std::string rulebase;
  std::string data, suite, validate;
  std::vector<std::string> free, fix;
  double bounds = 0.5;
  bool mirror = false;
  std::string method;
  std::size_t budget = 0;
  std::size_t population = 0;
  std::uint64_t seed = 1;
  unsigned jobs = 0;
  std::vector<tune::ObjectiveSpec> objectives;  // in command-line order
  std::vector<std::string> keep;
  std::string navigator;
  std::vector<std::string> controllers;
  std::vector<double> mu;
  std::string engine, integrator;
  std::size_t patience = 5;
  bool resume = false, quiet = false, list = false;
  std::string out;
};

// A word for the recorded command line: quoted when the shell would expand or split it.
std::string shell_word(const std::string& word) {
  if (!word.empty() && word.find_first_of(" \t'\"*?[]$&|;<>(){}\\`~#!") == std::string::npos) return word;
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// The command as recorded in the outputs: every option that can change the result (not
// --resume, --jobs, --quiet), so that a resumed run records what the uninterrupted one does.
std::string command_line(const TuneOptions& o) {
  std::string c = "fuzzynav tune " + shell_word(o.rulebase);
  const auto add = [&](const std::string& flag, const std::string& value) {
    c += " " + flag + (value.empty() ? "" : " " + shell_word(value));
  };
  if (!o.data.empty()) add("--data", o.data);
  if (!o.suite.empty()) add("--suite", o.suite);
  if (!o.validate.empty()) add("--validate", o.validate);
  for (const auto& g : o.free) add("--free", g);
  for (const auto& g : o.fix) add("--fix", g);
  if (o.bounds != 0.5) add("--bounds", number_text(o.bounds));
  if (o.mirror) add("--mirror", "");
  for (const auto& obj : o.objectives) add(obj.maximize ? "--maximize" : "--minimize", obj.metric);
  for (const auto& k : o.keep) add("--keep", k);
  if (!o.method.empty()) add("--method", o.method);
  if (o.budget) add("--budget", std::to_string(o.budget));
  if (o.population) add("--population", std::to_string(o.population));
  add("--seed", std::to_string(o.seed));
  if (o.patience != 5) add("--patience", std::to_string(o.patience));
  if (!o.controllers.empty()) add("--controllers", join_names(o.controllers));
  if (!o.mu.empty()) {
    std::string list;
    for (double m : o.mu) list += (list.empty() ? "" : ",") + experiment::mu_text(m);
    add("--mu", list);
  }
  if (!o.engine.empty()) add("--engine", o.engine);
  if (!o.integrator.empty()) add("--integrator", o.integrator);
  if (!o.navigator.empty()) add("--navigator", o.navigator);
  add("-o", o.out);
  for (std::size_t at = c.find(", "); at != std::string::npos; at = c.find(", ")) c.replace(at, 2, ",");
  return c;
}

// The suite's runs as `bench` plans them (every world x controller x mu), with what they share.
struct LoadedSuite {
  std::unique_ptr<experiment::BenchInputs> inputs;
  tune::SuiteSetup setup;
};

std::optional<LoadedSuite> load_suite(const std::string& path, const TuneOptions& o, unsigned jobs) {
  LoadedSuite loaded;
  experiment::RunInputs given;
  given.rulebase = o.rulebase;  // RULEBASE, whatever the suite or the navigator name
  given.navigator = o.navigator;
  given.engine = o.engine;
  given.integrator = o.integrator;
  loaded.inputs = experiment::load_bench_inputs(path, given, std::cerr);
  if (!loaded.inputs) return std::nullopt;
  std::optional<experiment::BenchPlan> plan =
      experiment::plan_bench(*loaded.inputs, o.controllers, o.mu, 1, 1, jobs, std::cerr);
  if (!plan) return std::nullopt;
  loaded.setup.name = loaded.inputs->suite.name;
  loaded.setup.worlds = std::move(plan->worlds);
  loaded.setup.runs = std::move(plan->runs);
  loaded.setup.context = loaded.inputs->context;
  loaded.setup.engine = std::string(sim::name_of(loaded.inputs->context.engine));
  if (loaded.setup.runs.empty()) {
    std::cerr << path << ": error: the suite has no run (no world, controller or friction value)\n";
    return std::nullopt;
  }
  return loaded;
}

bool is_suite_file(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext == ".json";
}

void print_result(const tune::TuneResult& r, const TuneOptions& o) {
  const auto v = [](double x) { return report::format_number(x, 4); };
  std::printf("tune: %s, %zu evaluations (%s)%s in %.1f s on %u threads: %.2f evaluations/s",
              r.optimiser.method.c_str(), r.history.size(), r.optimiser.stop_reason.c_str(),
              r.resumed ? (", " + std::to_string(r.resumed) + " from the history").c_str() : "", r.seconds,
              r.threads, r.evaluations_per_second);
  if (r.runs_per_evaluation > 0)
    std::printf(", %zu runs each, %.1f runs/s", r.runs_per_evaluation, r.runs_per_second);
  std::printf("\n");
  for (std::size_t k = 0; k < r.objectives.size(); ++k)
    std::printf("  %s: %s -> %s\n",
                (r.objectives[k].metric + (r.objectives[k].maximize ? " (maximize)" : " (minimize)")).c_str(),
                v(r.history[r.start].objectives[k]).c_str(), v(r.history[r.tuned].objectives[k]).c_str());
  if (!r.validation.empty() && r.tuned_validation)
    for (std::size_t k = 0; k < r.objectives.size(); ++k)
      std::printf("  validation %s: %s -> %s%s\n", r.objectives[k].metric.c_str(),
                  v(r.validation.front().objectives[k]).c_str(), v((*r.tuned_validation)[k]).c_str(),
                  r.stopped_early ? " (stopped early)" : "");
  if (!r.pareto.empty()) std::printf("  Pareto front: %zu rulebases (pareto.jsonl)\n", r.pareto.size());
  if (!r.new_gaps.empty())
    std::printf(
        "  coverage: %zu NEW GAP%s (input regions where no rule fires above %s; tune.json lists them)\n",
        r.new_gaps.size(), r.new_gaps.size() == 1 ? "" : "S", v(r.coverage_tuned.threshold).c_str());
  else
    std::printf("  coverage: no new gap\n");
  const std::filesystem::path out(o.out);
  std::printf("tuned: %s\nresults: %s, %s\nreport: %s\n", (out / r.tuned_file).string().c_str(),
              (out / "tune.json").string().c_str(), (out / "history.jsonl").string().c_str(),
              (out / "report.html").string().c_str());
}

int run_tune(const TuneOptions& o) {
  // Flags first: a usage error must not wait for the inputs.
  if (o.list) {
    if (!o.data.empty() || !o.suite.empty())
      throw UsageError{"--list-parameters lists the rulebase's parameters; it takes no --data or --suite"};
  } else {
    if (o.data.empty() == o.suite.empty())
      throw UsageError{"give one of --data DATA.csv and --suite SUITE.json"};
    if (o.out.empty()) throw UsageError{"-o/--out DIR is required (the output directory)"};
  }
  if (!o.data.empty() &&
      (!o.controllers.empty() || !o.mu.empty() || !o.engine.empty() || !o.integrator.empty()))
    throw UsageError{
        "--controllers, --mu, --engine and --integrator choose a suite's runs; they need --suite"};
  if (!o.validate.empty() && is_suite_file(o.validate) != !o.suite.empty())
    throw UsageError{"--validate takes a " +
                     std::string(o.suite.empty() ? "CSV file with --data" : "suite with --suite") +
                     ", got '" + o.validate + "'"};
  for (const std::string& c : o.controllers)
    if (!experiment::controller_kind(c))
      throw UsageError{"--controllers takes kinematic and/or dynamic, got '" + c + "'"};
  for (double m : o.mu) check_mu(m);
  if (!o.engine.empty()) check_engine(o.engine);
  if (!o.integrator.empty()) check_integrator(o.integrator);
  if (!o.navigator.empty() && o.suite.empty())
    throw UsageError{"--navigator chooses how a suite's runs sense and drive; it needs --suite"};
  if (o.patience == 0) throw UsageError{"--patience must be at least 1"};
  if (std::find(o.keep.begin(), o.keep.end(), "none") != o.keep.end() && o.keep.size() > 1)
    throw UsageError{"--keep none keeps nothing; it cannot be combined with other --keep metrics"};
  if (!o.keep.empty() && o.suite.empty() && !o.list)
    throw UsageError{"--keep is for suite metrics; it needs --suite"};
  const unsigned jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());

  tune::SpaceOptions space{o.bounds, o.free, o.fix, o.mirror};
  const std::optional<LoadedRulebase> rulebase = load_rulebase_or_report(o.rulebase, std::cerr);
  if (!rulebase) return kFailure;
  const std::optional<dsl::Format> format = dsl::format_from_extension(o.rulebase);
  try {
    if (o.list) {
      const bool all = o.free.empty() && o.fix.empty() && !o.mirror;
      std::vector<tune::Parameter> listed;
      if (all) {
        for (const tune::Parameter& p : tune::list_parameters(*rulebase->model, o.bounds))
          if (p.lower < p.upper) listed.push_back(p);
      } else {
        const tune::ParameterSpace s(*rulebase->model, space);
        for (const std::string& w : s.warnings()) std::cerr << o.rulebase << ": warning: " << w << "\n";
        for (std::size_t i = 0; i < s.parameters().size(); ++i)
          if (s.is_free(i)) listed.push_back(s.parameters()[i]);
      }
      std::cout << tune::parameter_listing(listed);
      return kSuccess;
    }

    tune::TuneRequest request;
    request.model = *rulebase->model;
    request.rulebase = o.rulebase;
    request.format = format.value_or(dsl::Format::Fll);
    request.space = space;
    request.objectives = o.objectives;
    if (!o.keep.empty()) {
      request.keep.emplace();
      for (const std::string& k : o.keep)
        if (k != "none") request.keep->push_back(k);
    }
    request.optimiser = {o.method, o.budget, o.population, o.seed,
                         std::max<std::size_t>(o.objectives.size(), 1)};
    request.jobs = jobs;
    request.patience = o.patience;
    request.resume = o.resume;
    request.quiet = o.quiet;
    request.out = o.out;
    request.command = command_line(o);
    request.validation_file = o.validate;

    std::optional<tune::DataSet> data, validation_data;
    std::optional<LoadedSuite> suite, validation_suite;
    if (!o.data.empty()) {
      tune::DataLoad load = tune::load_data(o.data, request.model);
      std::cerr << common::format(load.diagnostics);
      if (!load.data) return kFailure;
      data = std::move(load.data);
      request.data = &*data;
      request.data_file = o.data;
      if (!o.validate.empty()) {
        tune::DataLoad v = tune::load_data(o.validate, request.model);
        std::cerr << common::format(v.diagnostics);
        if (!v.data) return kFailure;
        validation_data = std::move(v.data);
        request.validation_data = &*validation_data;
      }
    } else {
      suite = load_suite(o.suite, o, jobs);
      if (!suite) return kFailure;
      request.suite = &suite->setup;
      request.suite_file = o.suite;
      if (!o.validate.empty()) {
        validation_suite = load_suite(o.validate, o, jobs);
        if (!validation_suite) return kFailure;
        request.validation_suite = &validation_suite->setup;
      }
    }
    const std::optional<tune::TuneResult> result = tune::run_tune(request, std::cerr);
    if (!result) return kFailure;
    print_result(*result, o);
    return kSuccess;
  } catch (const tune::TuneError& e) {
    if (e.usage) throw UsageError{e.what()};
    std::cerr << o.rulebase << ": error: " << e.what() << "\n";
    return kFailure;
  }
}

const CommandRegistration registration{Command{
    "tune",
    "Tune a rulebase's parameters to data or to benchmark objectives (constraints, symmetry, Pareto fronts)",
    62, [](CLI::App& sub) -> Runner {
      auto o = std::make_shared<TuneOptions>();
      sub.add_option("RULEBASE", o->rulebase, "Rulebase file (.fll, .json, .fis)")->required();
      auto* data =
          sub.add_option("--data", o->data, "CSV of samples: a header naming the inputs and target outputs");
      auto* suite =
          sub.add_option("--suite", o->suite, "Benchmark suite: each candidate runs it as bench does");
      data->excludes(suite);
      sub.add_option("--free", o->free,
                     "Glob of parameters to tune (repeatable; default: every MF parameter)");
      sub.add_option("--fix", o->fix, "Glob of parameters to keep (repeatable; after --free)");
      sub.add_option("--bounds", o->bounds,
                     "Search bounds: this fraction of each range width around the start (0.5)")
          ->check(CLI::PositiveNumber);
      sub.add_flag("--mirror", o->mirror, "Tie mirrored parameters through the rulebase's mirror map");
      sub.add_option(
          "--method", o->method,
          "cmaes (default), xnes, pso, sade, bobyqa, nelder-mead, GLOBAL+bobyqa; nsga2 (default, 2+ "
          "objectives)");
      auto* budget = sub.add_option("--budget", o->budget,
                                    "Objective evaluations (default 2000 with --data, 300 with --suite)")
                         ->check(whole_number());
      sub.add_option("--population", o->population, "Population of the method (default: the method's)")
          ->check(whole_number());
      sub.add_option("--seed", o->seed, "Seed of the search (default 1)")->check(whole_number());
      sub.add_option("--jobs", o->jobs,
                     "Threads 1 to 1024 (default: all cores); the result does not depend on it")
          ->check(whole_number())
          ->check(CLI::Range(1u, 1024u));
      sub.add_option(
          "--validate", o->validate,
          "Held-out CSV (with --data) or suite (with --suite): keep the best candidate by it, stop early");
      sub.add_option("--patience", o->patience,
                     "Validation checks without improvement before stopping (default 5)")
          ->check(whole_number());
      auto* minimize = sub.add_option("--minimize", "Objective to minimise (repeatable)");
      auto* maximize = sub.add_option("--maximize", "Objective to maximise (repeatable)");
      minimize->type_name("METRIC")->allow_extra_args(false)->expected(1)->multi_option_policy(
          CLI::MultiOptionPolicy::TakeAll);
      maximize->type_name("METRIC")->allow_extra_args(false)->expected(1)->multi_option_policy(
          CLI::MultiOptionPolicy::TakeAll);
      sub.add_option(
          "--keep", o->keep,
          "Suite metric no candidate may do worse on than the start (repeatable; default: success and "
          "collisions; "
          "none: no such constraint)");
      sub.add_option(
          "--navigator", o->navigator,
          "Navigator file of the suite's runs (docs/navigation.md; default: the suite's, else the paper's)");
      sub.add_option("--controllers", o->controllers, "Controllers, comma-separated (default: the suite's)")
          ->delimiter(',');
      sub.add_option(
             "--mu", o->mu,
             "Floor friction values in " + mu_range_text() + ", comma-separated (default: the suite's)")
          ->delimiter(',');
      sub.add_option("--engine", o->engine, "Fuzzy engine of the runs: native (default) or fuzzylite");
      sub.add_option("--integrator", o->integrator, integrator_help() + " (default: each world's)");
      sub.add_flag("--resume", o->resume,
                   "Continue DIR/history.jsonl after a kill: the same result as one run");
      sub.add_flag("--list-parameters", o->list, "Print the tunable parameters: NAME VALUE LOWER UPPER");
      add_output_option(sub, o->out,
                        "Output directory: tuned.EXT, tune.json, history.jsonl, report.html, ...");
      sub.add_flag("--quiet", o->quiet, "No progress on stderr");
      return [o, &sub, minimize, maximize, budget] {
        if (budget->count() > 0 && o->budget == 0) throw UsageError{"--budget must be at least 1 evaluation"};
        // Objectives in the order given, --minimize and --maximize interleaved.
        o->objectives.clear();
        std::size_t next_min = 0, next_max = 0;
        for (const CLI::Option* opt : sub.parse_order()) {
          if (opt == minimize) o->objectives.push_back({minimize->results().at(next_min++), false});
          if (opt == maximize) o->objectives.push_back({maximize->results().at(next_max++), true});
        }
        return run_tune(*o);
      };
    }}};

}  // namespace
}  // namespace fuzzynav::app
