// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav bench SUITE --out DIR: every world x controller x mu of a benchmark suite, in parallel,
// one JSON line per run appended to DIR/runs.jsonl, then DIR/summary.json, DIR/summary.md and
// DIR/report.html (docs/benchmarks.md). The bench itself is experiment::run_bench.
#include <CLI/App.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>
#include <thread>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "experiment/bench.hpp"
#include "experiment/bench_report.hpp"
#include "experiment/usage_error.hpp"

namespace fuzzynav::app {
namespace {

struct BenchOptions {
  std::string suite;
  std::vector<std::string> controllers;
  std::vector<double> mu;
  experiment::RunInputs inputs;
  unsigned jobs = 0;
  std::string shard;
  bool resume = false;
  std::string out;
  std::size_t worst = 6;
  bool quiet = false;
};

template <typename List>
std::optional<std::size_t> repeated(const List& list) {
  for (std::size_t i = 0; i < list.size(); ++i)
    if (std::find(list.begin(), list.begin() + static_cast<long>(i), list[i]) !=
        list.begin() + static_cast<long>(i))
      return i;
  return std::nullopt;
}

int run_bench(const BenchOptions& o) {
  // Flags first: a usage error must not wait for the suite.
  for (const std::string& c : o.controllers)
    if (!experiment::controller_kind(c))
      throw UsageError{"--controllers takes kinematic and/or dynamic, got '" + c + "'"};
  for (double m : o.mu) check_mu(m);
  if (const auto i = repeated(o.controllers))
    throw UsageError{"--controllers lists '" + o.controllers[*i] + "' twice"};
  if (const auto i = repeated(o.mu))
    throw UsageError{"--mu lists " + experiment::mu_text(o.mu[*i]) + " twice"};
  if (!o.inputs.engine.empty()) check_engine(o.inputs.engine);
  if (!o.inputs.integrator.empty()) check_integrator(o.inputs.integrator);
  experiment::BenchRequest request;
  if (!o.shard.empty()) {
    const auto shard = experiment::parse_shard(o.shard);
    if (!shard)
      throw UsageError{"--shard must be K/N with 1 <= K <= N (shards are numbered from 1), got '" + o.shard +
                       "'"};
    std::tie(request.shard, request.shard_count) = *shard;
  }
  request.suite = o.suite;
  request.inputs = o.inputs;
  request.controllers = o.controllers;
  request.mu = o.mu;
  request.jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  request.resume = o.resume;
  request.out = o.out;
  request.worst = o.worst;
  request.quiet = o.quiet;

  std::optional<experiment::BenchOutcome> outcome;
  try {
    outcome = experiment::run_bench(request, std::cerr);
  } catch (const experiment::UsageError& e) {
    throw UsageError{e.what()};
  }
  if (!outcome) return kFailure;
  const std::filesystem::path out(o.out);
  std::printf("bench: %s, %zu runs (%zu new) in %.1f s on %u threads\n", outcome->suite_name.c_str(),
              outcome->records.size(), outcome->new_runs, outcome->seconds, outcome->threads);
  std::cout << experiment::configuration_table(outcome->records);
  std::printf("runs: %s\nsummary: %s, %s\nreport: %s\n", (out / "runs.jsonl").string().c_str(),
              (out / "summary.json").string().c_str(), (out / "summary.md").string().c_str(),
              (out / "report.html").string().c_str());
  return kSuccess;
}

const CommandRegistration registration{Command{
    "bench",
    "Run a benchmark suite: every world x controller x mu in parallel, BARN scores, summaries, report", 61,
    [](CLI::App& sub) -> Runner {
      auto o = std::make_shared<BenchOptions>();
      sub.add_option("suite", o->suite, "Suite file (scenarios/suites/*.json, docs/benchmarks.md)")
          ->required();
      add_list_option(sub, "--controllers", o->controllers,
                      "Controllers, comma-separated (default: the suite's)");
      add_number_list_option(
          sub, "--mu", o->mu,
          "Floor friction values in " + mu_range_text() + ", comma-separated (default: the suite's)");
      sub.add_option("--rulebase", o->inputs.rulebase,
                     "Rulebase file (default: the navigator's given by --navigator, else the suite's)");
      sub.add_option("--navigator", o->inputs.navigator,
                     "Navigator file (docs/navigation.md; default: the suite's, else the paper's)");
      sub.add_option("--vehicle", o->inputs.vehicle, "Vehicle file (default: the suite's, else Table A1)");
      sub.add_option("--engine", o->inputs.engine, "Fuzzy engine: native (default) or fuzzylite");
      sub.add_option("--integrator", o->inputs.integrator, integrator_help() + " (default: each world's)");
      sub.add_option("--jobs", o->jobs, "Threads 1 to 1024 (default: all cores)")
          ->check(whole_number())
          ->check(CLI::Range(1u, 1024u));
      sub.add_option("--shard", o->shard,
                     "Run shard K of N (1 <= K <= N): a stable 1/N of the runs, by a hash of each run");
      sub.add_flag("--resume", o->resume, "Continue DIR/runs.jsonl: skip the runs already in it");
      add_output_option(sub, o->out, "Output directory: runs.jsonl, summary.json, summary.md, report.html")
          ->required();
      sub.add_option("--worst", o->worst, "Worst worlds shown with their traces in report.html (default 6)")
          ->check(whole_number());
      sub.add_flag("--quiet", o->quiet, "No progress on stderr");
      return [o] { return run_bench(*o); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
