// fuzzynav bench-merge DIR... --out DIR: joins the output directories of `fuzzynav bench --shard`
// (or of separate runs of the same suite) into one, with the summaries and the report of the
// whole. Refuses directories made from other suites or inputs, and runs found twice.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "apps/cmd_bench.hpp"
#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "sim/output.hpp"
#include "sim/run_output.hpp"

namespace fuzzynav::app {
namespace {

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out;
  std::size_t worst = 6;
  unsigned jobs = 0;
};

// The record without the fields that depend on the wall clock, to tell a repeated run (same
// results) from a conflicting one.
std::string comparable(const std::string& line) {
  nlohmann::ordered_json json = nlohmann::ordered_json::parse(line, nullptr, false);
  if (json.is_object()) {
    sim::strip_clock_fields(json);
  }
  return json.dump();
}

int run_merge(const MergeOptions& o) {
  const unsigned jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  const std::filesystem::path out(o.out);
  std::error_code error;
  for (const std::string& input : o.inputs)
    if (std::filesystem::equivalent(input, out, error))
      throw UsageError{"--out must not be one of the merged directories (" + input + ")"};

  std::vector<BenchManifest> manifests;
  std::vector<sim::RunRecord> records;
  std::map<std::string, std::pair<std::string, std::size_t>> origin;  // key -> (directory, record index)
  bool failed = false;
  for (const std::string& input : o.inputs) {
    std::string problem;
    const std::optional<BenchManifest> manifest = read_manifest(input, problem);
    if (!manifest) {
      std::cerr << problem << "\n";
      return kFailure;
    }
    if (!manifests.empty()) {
      const BenchManifest& first = manifests.front();
      const char* what = manifest->suite_fingerprint != first.suite_fingerprint
                             ? "another suite (or another version of it)"
                         : manifest->inputs_fingerprint != first.inputs_fingerprint
                             ? "another rulebase, vehicle, engine or integrator"
                             : nullptr;
      if (what) {
        std::cerr << (std::filesystem::path(input) / "bench.json").string() << ": error: made from " << what
                  << " than " << o.inputs.front() << ": these runs do not belong together\n";
        return kFailure;
      }
    }
    manifests.push_back(*manifest);
    const std::filesystem::path file = std::filesystem::path(input) / "runs.jsonl";
    if (!std::filesystem::exists(file, error)) {
      std::cerr << file.string() << ": error: missing: " << input << " holds no runs\n";
      return kFailure;
    }
    sim::RunsFile runs = sim::read_runs(file);
    std::cerr << dsl::format(runs.diagnostics);
    if (!runs.diagnostics.empty()) return kFailure;
    if (runs.truncated_tail)
      std::cerr << file.string() << ": warning: its last line was cut short (the bench was killed): ignored; "
                << "finish that directory with --resume first\n";
    for (sim::RunRecord& r : runs.records) {
      const auto [it, inserted] = origin.emplace(r.key(), std::pair{input, records.size()});
      if (!inserted) {
        const sim::RunRecord& other = records[it->second.second];
        if (comparable(other.line) == comparable(r.line))
          std::cerr << file.string() << ": error: run " << r.key() << " is also in " << it->second.first
                    << " (a duplicate: the same results twice; were the shards overlapping?)\n";
        else
          std::cerr << file.string() << ": error: run " << r.key() << " conflicts with the one in "
                    << it->second.first << " (the same run with different results"
                    << (other.fingerprint != r.fingerprint ? ", from other inputs" : "") << ")\n";
        failed = true;
        continue;
      }
      records.push_back(std::move(r));
    }
  }
  if (failed) return kFailure;

  // The suite, when it is still there, for the completeness check and the report's traces.
  const BenchManifest& first = manifests.front();
  std::unique_ptr<BenchInputs> inputs;
  {
    std::ostringstream quiet;
    inputs = load_bench_inputs(first.suite_path, first.rulebase_path, first.engine, quiet, first.integrator);
    if (inputs &&
        make_manifest(*inputs, first.controllers, first.mu, "").suite_fingerprint != first.suite_fingerprint)
      inputs.reset();  // the suite file changed since
    if (inputs && make_manifest(*inputs, first.controllers, first.mu, "").inputs_fingerprint !=
                      first.inputs_fingerprint)
      inputs.reset();
  }
  if (!inputs) {
    std::cerr
        << "bench-merge: note: " << first.suite_path
        << " (or its rulebase) is not available as it was: no completeness check, no traces in the report\n";
  } else {
    std::size_t expected = 0;
    std::vector<std::string> missing;
    std::set<std::string> controllers_and_mu;
    for (const BenchManifest& m : manifests)
      for (const std::string& c : m.controllers)
        for (double mu : m.mu) controllers_and_mu.insert(c + "|" + sim::mu_text(mu));
    for (const std::string& id : sim::suite_world_ids(inputs->suite))
      for (const std::string& cm : controllers_and_mu) {
        ++expected;
        if (!origin.count(id + "|" + cm)) missing.push_back(id + "|" + cm);
      }
    if (!missing.empty()) {
      std::cerr << "bench-merge: warning: " << missing.size() << " of " << expected
                << " runs are missing, e.g.";
      for (std::size_t i = 0; i < missing.size() && i < 5; ++i) std::cerr << " " << missing[i];
      std::cerr << " (a shard not merged, or not finished)\n";
    }
  }

  sim::ensure_directory(out);
  sim::sort_records(records);
  std::string lines;
  for (const sim::RunRecord& r : records) lines += r.line + "\n";
  BenchManifest merged = first;
  merged.shard.clear();
  merged.merged_from = o.inputs;
  sim::write_file_atomic(out / "runs.jsonl", lines);
  sim::write_file_atomic(out / "bench.json", manifest_json(merged));
  write_bench_outputs(out, records, inputs.get(), o.worst, jobs);
  std::printf("bench-merge: %zu runs from %zu directories\n", records.size(), o.inputs.size());
  std::cout << configuration_table(records);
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
