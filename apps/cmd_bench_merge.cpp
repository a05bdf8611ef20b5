// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav bench-merge DIR... --out DIR: joins the output directories of `fuzzynav bench --shard`
// (or of separate runs of the same suite) into one, with the summaries and the report of the
// whole (experiment::merge_benches). Refuses directories made from other suites or inputs, runs
// found twice and records that are not runs of the benches' plan.
#include <CLI/App.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "experiment/bench.hpp"
#include "experiment/bench_report.hpp"
#include "experiment/usage_error.hpp"

namespace fuzzynav::app {
namespace {

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out;
  std::size_t worst = 6;
  unsigned jobs = 0;
};

int run_merge(const MergeOptions& o) {
  experiment::MergeRequest request;
  request.directories = o.inputs;
  request.out = o.out;
  request.worst = o.worst;
  request.jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::optional<experiment::MergeOutcome> outcome;
  try {
    outcome = experiment::merge_benches(request, std::cerr);
  } catch (const experiment::UsageError& e) {
    throw UsageError{e.what()};
  }
  if (!outcome) return kFailure;
  const std::filesystem::path out(o.out);
  std::printf("bench-merge: %zu runs from %zu directories\n", outcome->records.size(), outcome->directories);
  std::cout << experiment::configuration_table(outcome->records);
  std::printf("runs: %s\nsummary: %s, %s\nreport: %s\n", (out / "runs.jsonl").string().c_str(),
              (out / "summary.json").string().c_str(), (out / "summary.md").string().c_str(),
              (out / "report.html").string().c_str());
  return kSuccess;
}

const CommandRegistration registration{Command{
    "bench-merge", "Join the output directories of bench shards into one, with its summaries and report", 62,
    [](CLI::App& sub) -> Runner {
      auto o = std::make_shared<MergeOptions>();
      sub.add_option("dirs", o->inputs, "Output directories of fuzzynav bench (e.g. one per --shard)")
          ->required();
      add_output_option(sub, o->out,
                        "The merged directory: runs.jsonl, summary.json, summary.md, report.html")
          ->required();
      sub.add_option("--worst", o->worst, "Worst worlds shown with their traces in report.html (default 6)")
          ->check(whole_number());
      sub.add_option("--jobs", o->jobs,
                     "Threads for re-running the worst worlds' traces 1 to 1024 (default: all cores)")
          ->check(whole_number())
          ->check(CLI::Range(1u, 1024u));
      return [o] { return run_merge(*o); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
