// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

#include "experiment/bench_report.hpp"
#include "experiment/directory.hpp"
#include "experiment/progress.hpp"
#include "experiment/usage_error.hpp"
#include "sim/output.hpp"

namespace fuzzynav::experiment {

namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string shard_text(unsigned shard, unsigned shard_count) {
  return shard_count > 1 ? std::to_string(shard) + "/" + std::to_string(shard_count) : std::string();
}

}  // namespace

std::optional<BenchPlan> plan_bench(const BenchInputs& inputs, std::vector<std::string> controllers,
                                    std::vector<double> mu, unsigned shard, unsigned shard_count,
                                    unsigned threads, std::ostream& err) {
  BenchPlan plan;
  plan.controllers = controllers.empty() ? inputs.suite.controllers : std::move(controllers);
  plan.mu = mu.empty() ? inputs.suite.mu : std::move(mu);
  plan.shard = shard;
  plan.shard_count = shard_count;
  std::vector<sim::ControllerKind> kinds;
  for (const std::string& c : plan.controllers) {
    const std::optional<sim::ControllerKind> kind = controller_kind(c);
    if (!kind) throw UsageError("--controllers takes kinematic and/or dynamic, got '" + c + "'");
    kinds.push_back(*kind);
  }
  // The runs of this shard, then the worlds they need.
  std::vector<std::string> wanted;
  for (const std::string& id : sim::suite_world_ids(inputs.suite))
    for (const std::string& c : plan.controllers)
      for (double m : plan.mu)
        if (in_shard(run_key(id, c, m), shard, shard_count) && (wanted.empty() || wanted.back() != id))
          wanted.push_back(id);
  const auto start = std::chrono::steady_clock::now();
  sim::SuiteWorlds worlds = sim::expand_suite(inputs.suite, inputs.footprint, threads, &wanted);
  apply_integrator(worlds, inputs);
  plan.expand_seconds = seconds_since(start);
  err << dsl::format(worlds.diagnostics);
  if (dsl::has_errors(worlds.diagnostics)) return std::nullopt;
  plan.worlds = std::move(worlds.worlds);
  for (BatchRun& run : plan_runs(plan.worlds, kinds, plan.mu))
    if (in_shard(run.key, shard, shard_count)) plan.runs.push_back(std::move(run));
  return plan;
}

std::optional<std::pair<unsigned, unsigned>> parse_shard(std::string_view text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos || slash == 0 || slash + 1 >= text.size() || slash > 6 ||
      text.size() - slash - 1 > 6 || text.find_first_not_of("0123456789/") != std::string_view::npos ||
      text.find('/', slash + 1) != std::string_view::npos)
    return std::nullopt;
  const unsigned k = static_cast<unsigned>(std::stoul(std::string(text.substr(0, slash))));
  const unsigned n = static_cast<unsigned>(std::stoul(std::string(text.substr(slash + 1))));
  if (n < 1 || n > kMaxShards || k < 1 || k > n) return std::nullopt;
  return std::pair{k, n};
}

std::optional<std::string> plan_excludes(const RunRecord& r, const std::vector<std::string>& controllers,
                                         const std::vector<double>& mu, unsigned shard,
                                         unsigned shard_count) {
  if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end())
    return "is not a run of this bench (controller '" + r.controller + "' is not among its controllers)";
  if (std::find(mu.begin(), mu.end(), r.mu) == mu.end())
    return "is not a run of this bench (mu " + mu_text(r.mu) + " is not among its friction values)";
  if (!in_shard(r.key(), shard, shard_count))
    return std::string("is not a run of this bench (it belongs to another shard than ") +
           std::to_string(shard) + "/" + std::to_string(shard_count) + ")";
  return std::nullopt;
}

std::optional<std::string> check_record(const RunRecord& r, const BatchRun* planned, const BenchPlan& plan,
                                        const BatchContext& context) {
  if (!planned) {
    if (auto why = plan_excludes(r, plan.controllers, plan.mu, plan.shard, plan.shard_count)) return why;
    return "is not a run of this bench (the suite has no world '" + r.world + "')";
  }
  const sim::SuiteWorld& world = plan.worlds[planned->world];
  if (r.fingerprint != run_fingerprint(world, *planned, context))
    return std::string("was made from other inputs (the suite, rulebase, vehicle or engine changed)");
  if (r.world_index != world.index || r.group != world.group || r.generator != world.generator ||
      r.difficulty != world.difficulty || r.seed != world.seed)
    return std::string("does not describe the suite's world ") + world.id +
           " (world_index, group, generator, difficulty or seed differ)";
  if (r.success != run_success(r.reached_goal, r.end_reason, r.collisions))
    return std::string("has a success its end_reason, reached_goal and collisions contradict");
  const double t_opt = world.optimal_path_length_m / context.nominal_speed;
  const double score = barn_score(r.success, r.trip_time_s.value_or(std::nan("")), t_opt);
  // The score as written and read back (shortest round-trip text): equal, to the last bit.
  if (!(std::abs(score - r.score) <= 1e-12 * std::max(1.0, std::abs(score))))
    return "has a score of " + mu_text(r.score) + " where its trip time gives " + mu_text(score);
  return std::nullopt;
}

std::optional<BenchOutcome> run_bench(const BenchRequest& q, std::ostream& err) {
  const auto start = std::chrono::steady_clock::now();
  const unsigned jobs = std::max(1u, q.jobs);
  const std::unique_ptr<BenchInputs> inputs = load_bench_inputs(q.suite, q.inputs, err);
  if (!inputs) return std::nullopt;

  const fs::path& out = q.out;
  const fs::path runs_file = out / "runs.jsonl";
  std::string lock_error;
  std::optional<DirectoryLock> lock = DirectoryLock::acquire(out, command_description(), lock_error);
  if (!lock) {
    err << lock_error << "\n";
    return std::nullopt;
  }
  std::error_code exists_error;
  if (fs::exists(runs_file, exists_error) && !q.resume) {
    lock->keep();
    err << runs_file.string()
        << ": error: already exists: continue it with --resume, or choose another --out\n";
    return std::nullopt;
  }
  const std::string shard = shard_text(q.shard, q.shard_count);
  RunsFile existing;
  if (q.resume) {
    lock->keep();
    existing = read_runs(runs_file);
    err << dsl::format(existing.diagnostics);
    if (!existing.diagnostics.empty()) return std::nullopt;
    if (!existing.records.empty()) {
      std::string error;
      const std::optional<BenchManifest> previous = read_manifest(out, error);
      if (previous && previous->shard != shard) {
        err << (out / "bench.json").string() << ": error: these runs are shard '" << previous->shard
            << "', not '" << shard << "': resume with the same --shard\n";
        return std::nullopt;
      }
    }
    if (existing.truncated_tail)
      err << runs_file.string()
          << ": note: ignoring its truncated last line (a run cut short); it is run again\n";
    if (existing.duplicates > 0)
      err << runs_file.string() << ": note: " << existing.duplicates
          << " line(s) repeat a run with the same results (two writers before the directory was locked?): "
             "kept once\n";
  }

  std::optional<BenchPlan> plan = plan_bench(*inputs, q.controllers, q.mu, q.shard, q.shard_count, jobs, err);
  if (!plan) return std::nullopt;
  const BenchManifest manifest = make_manifest(*inputs, plan->controllers, plan->mu, shard);

  // --resume: keep the records of planned runs made from the same inputs, run the others.
  std::map<std::string, const BatchRun*> planned;
  for (const BatchRun& run : plan->runs) planned[run.key] = &run;
  std::set<std::string> done;
  std::vector<RunRecord> records;
  for (const RunRecord& r : existing.records) {
    const auto found = planned.find(r.key());
    if (const std::optional<std::string> problem =
            check_record(r, found == planned.end() ? nullptr : found->second, *plan, inputs->context)) {
      err << runs_file.string() << ": error: run " << r.key() << " " << *problem
          << (found == planned.end() ? ": other --controllers, --mu or --shard? choose another --out\n"
                                     : ": choose another --out\n");
      return std::nullopt;
    }
    done.insert(r.key());
    records.push_back(r);
  }
  std::vector<BatchRun> to_run;
  for (const BatchRun& run : plan->runs)
    if (!done.count(run.key)) to_run.push_back(run);

  lock->keep();
  // At once, not with the command's output set: a bench killed midway is resumed from this
  // manifest and the appended runs.jsonl.
  sim::write_file_atomic(out / "bench.json", manifest_json(manifest), sim::Publish::Now);
  char line[512];
  std::snprintf(line, sizeof line, "bench: %s: %zu worlds (made in %.2f s), %zu runs%s%s, %u threads\n",
                inputs->suite.name.c_str(), plan->worlds.size(), plan->expand_seconds, plan->runs.size(),
                shard.empty() ? "" : (" (shard " + shard + ")").c_str(),
                records.empty() ? "" : (", " + std::to_string(records.size()) + " already done").c_str(),
                jobs);
  err << line << std::flush;
  BenchOutcome outcome;
  outcome.resumed_runs = records.size();
  {
    if (existing.duplicates > 0) {
      // The kept records without their repeats, in place at once (a kill from now on leaves a
      // file without them), before the appender opens it.
      sort_records(records);
      sim::write_file_atomic(runs_file, records_text(records), sim::Publish::Now);
    }
    RunsAppender appender(runs_file, existing.truncated_tail && existing.duplicates == 0
                                         ? std::optional(existing.complete_bytes)
                                         : std::nullopt);
    Progress progress("bench", to_run.size(), q.quiet);
    run_batch(plan->worlds, to_run, inputs->context, jobs, [&](std::size_t i, const sim::RunResult& result) {
      const BatchRun& run = to_run[i];
      RunRecord record = make_record(plan->worlds[run.world], run, result.metrics, inputs->context);
      appender.append(record.line);
      progress.finished(record.success);
      records.push_back(std::move(record));
    });
    appender.sync();
  }

  // The whole file again, in suite order (atomically: a kill now leaves the appended file).
  sort_records(records);
  sim::write_file_atomic(runs_file, records_text(records));
  write_bench_outputs(out, records, inputs.get(), q.worst, jobs);
  outcome.suite_name = inputs->suite.name;
  outcome.records = std::move(records);
  outcome.new_runs = to_run.size();
  outcome.threads = jobs;
  outcome.seconds = seconds_since(start);
  return outcome;
}

std::optional<MergeOutcome> merge_benches(const MergeRequest& q, std::ostream& err) {
  const unsigned jobs = std::max(1u, q.jobs);
  const fs::path& out = q.out;
  std::error_code error;
  for (const std::string& input : q.directories)
    if (fs::equivalent(input, out, error))
      throw UsageError("--out must not be one of the merged directories (" + input + ")");

  std::vector<BenchManifest> manifests;
  std::vector<RunRecord> records;
  std::map<std::string, std::pair<std::string, std::size_t>> origin;  // key -> (directory, record index)
  std::vector<std::size_t> manifest_of;                               // per record
  bool failed = false;
  for (const std::string& input : q.directories) {
    if (const std::optional<std::string> writer = directory_writer(input)) {
      err << input << ": error: still being written by " << *writer << ": merge it when it has finished\n";
      return std::nullopt;
    }
    std::string problem;
    const std::optional<BenchManifest> manifest = read_manifest(input, problem);
    if (!manifest) {
      err << problem << "\n";
      return std::nullopt;
    }
    if (!manifests.empty()) {
      const BenchManifest& first = manifests.front();
      const char* what =
          manifest->suite_fingerprint != first.suite_fingerprint ? "another suite (or another version of it)"
          : manifest->inputs_fingerprint != first.inputs_fingerprint ? "another rulebase, vehicle or engine"
          : manifest->integrator != first.integrator                 ? "another integrator"
                                                                     : nullptr;
      if (what) {
        err << (fs::path(input) / "bench.json").string() << ": error: made from " << what << " than "
            << q.directories.front() << ": these runs do not belong together\n";
        return std::nullopt;
      }
    }
    manifests.push_back(*manifest);
    const fs::path file = fs::path(input) / "runs.jsonl";
    if (!fs::exists(file, error)) {
      err << file.string() << ": error: missing: " << input << " holds no runs\n";
      return std::nullopt;
    }
    RunsFile runs = read_runs(file);
    err << dsl::format(runs.diagnostics);
    if (!runs.diagnostics.empty()) return std::nullopt;
    if (runs.truncated_tail)
      err << file.string() << ": warning: its last line was cut short (the bench was killed): ignored; "
          << "finish that directory with --resume first\n";
    for (RunRecord& r : runs.records) {
      const auto [it, inserted] = origin.emplace(r.key(), std::pair{input, records.size()});
      if (!inserted) {
        const RunRecord& other = records[it->second.second];
        if (comparable_record(other.line) == comparable_record(r.line))
          err << file.string() << ": error: run " << r.key() << " is also in " << it->second.first
              << " (a duplicate: the same results twice; were the shards overlapping?)\n";
        else
          err << file.string() << ": error: run " << r.key() << " conflicts with the one in "
              << it->second.first << " (the same run with different results"
              << (other.fingerprint != r.fingerprint ? ", from other inputs" : "") << ")\n";
        failed = true;
        continue;
      }
      records.push_back(std::move(r));
      manifest_of.push_back(manifests.size() - 1);
    }
  }
  if (failed) return std::nullopt;

  // The suite, when it is still there as it was: every record checked against the plan of the
  // bench that made it, the completeness check and the report's traces.
  const BenchManifest& first = manifests.front();
  std::unique_ptr<BenchInputs> inputs;
  {
    std::ostringstream quiet;
    inputs = load_bench_inputs(first.suite_path, first.run_inputs(), quiet);
    if (inputs) {
      const BenchManifest now = make_manifest(*inputs, first.controllers, first.mu, "");
      if (now.suite_fingerprint != first.suite_fingerprint ||
          now.inputs_fingerprint != first.inputs_fingerprint)
        inputs.reset();  // the suite or its rulebase changed since
    }
  }
  // Each directory's own plan: its controllers, friction values and shard.
  struct OwnPlan {
    unsigned shard = 1, shard_count = 1;
  };
  std::vector<OwnPlan> own(manifests.size());
  for (std::size_t m = 0; m < manifests.size(); ++m) {
    if (manifests[m].shard.empty()) continue;
    const auto parsed = parse_shard(manifests[m].shard);
    if (!parsed) {
      err << (fs::path(q.directories[m]) / "bench.json").string() << ": error: not a bench manifest (shard '"
          << manifests[m].shard << "' is not K/N)\n";
      return std::nullopt;
    }
    own[m] = {parsed->first, parsed->second};
  }
  const auto report = [&](std::size_t i, const std::string& problem) {
    err << (fs::path(q.directories[manifest_of[i]]) / "runs.jsonl").string() << ": error: run "
        << records[i].key() << " " << problem << "\n";
    failed = true;
  };
  for (std::size_t i = 0; i < records.size(); ++i) {
    const BenchManifest& m = manifests[manifest_of[i]];
    if (auto why = plan_excludes(records[i], m.controllers, m.mu, own[manifest_of[i]].shard,
                                 own[manifest_of[i]].shard_count))
      report(i, *why);
  }
  if (failed) return std::nullopt;
  MergeOutcome outcome;
  if (!inputs) {
    err << "bench-merge: note: " << first.suite_path
        << " (or its rulebase or vehicle) is not available as it was: records checked against the "
           "benches' controllers, friction values and shards only; no completeness check, no traces in the "
           "report\n";
  } else {
    // The whole suite's plan (the union of the directories' controllers and mu), its worlds made
    // once: each record must be a run of it made from these inputs.
    std::set<std::string> controllers_and_mu;
    std::vector<std::string> all_controllers;
    std::vector<double> all_mu;
    for (const BenchManifest& m : manifests) {
      for (const std::string& c : m.controllers) {
        if (std::find(all_controllers.begin(), all_controllers.end(), c) == all_controllers.end())
          all_controllers.push_back(c);
        for (double mu : m.mu) controllers_and_mu.insert(c + "|" + mu_text(mu));
      }
      for (double mu : m.mu)
        if (std::find(all_mu.begin(), all_mu.end(), mu) == all_mu.end()) all_mu.push_back(mu);
    }
    std::ostringstream diagnostics;
    std::optional<BenchPlan> whole;
    try {
      whole = plan_bench(*inputs, all_controllers, all_mu, 1, 1, jobs, diagnostics);
    } catch (const UsageError& e) {  // a manifest naming a controller that is not one
      err << (fs::path(q.directories.front()) / "bench.json").string() << ": error: not a bench manifest ("
          << e.what() << ")\n";
      return std::nullopt;
    }
    if (!whole) {
      err << diagnostics.str();
      return std::nullopt;
    }
    std::map<std::string, const BatchRun*> planned;
    for (const BatchRun& run : whole->runs) planned[run.key] = &run;
    for (std::size_t i = 0; i < records.size(); ++i) {
      const auto found = planned.find(records[i].key());
      if (auto problem = check_record(records[i], found == planned.end() ? nullptr : found->second, *whole,
                                      inputs->context))
        report(i, *problem);
    }
    if (failed) return std::nullopt;
    outcome.checked = true;
    std::size_t expected = 0;
    std::vector<std::string> missing;
    for (const std::string& id : sim::suite_world_ids(inputs->suite))
      for (const std::string& cm : controllers_and_mu) {
        ++expected;
        if (!origin.count(id + "|" + cm)) missing.push_back(id + "|" + cm);
      }
    if (!missing.empty()) {
      err << "bench-merge: warning: " << missing.size() << " of " << expected << " runs are missing, e.g.";
      for (std::size_t i = 0; i < missing.size() && i < 5; ++i) err << " " << missing[i];
      err << " (a shard not merged, or not finished)\n";
    }
  }
  if (failed) return std::nullopt;

  std::string lock_error;
  std::optional<DirectoryLock> lock = DirectoryLock::acquire(out, command_description(), lock_error);
  if (!lock) {
    err << lock_error << "\n";
    return std::nullopt;
  }
  lock->keep();
  sort_records(records);
  BenchManifest merged = first;
  merged.shard.clear();
  merged.merged_from = q.directories;
  sim::write_file_atomic(out / "runs.jsonl", records_text(records));
  sim::write_file_atomic(out / "bench.json", manifest_json(merged));
  write_bench_outputs(out, records, inputs.get(), q.worst, jobs);
  outcome.records = std::move(records);
  outcome.directories = q.directories.size();
  return outcome;
}

}  // namespace fuzzynav::experiment
