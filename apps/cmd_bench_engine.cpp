// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav bench-engine: the native engine against fuzzylite 6 on the same random inputs.
//
//   fuzzynav bench-engine FILE|DIR... [--json] [--n N] [--seed S] [--c]
//
// For each rulebase (a directory stands for every .fll, .fcl and .fis file under it, searched
// recursively), N random input vectors (uniform over each input's range) are evaluated by both
// engines, interleaved batch by batch (fuzzy_engine/benchmark.hpp). Reported per file: the
// medians over batches of the thread CPU time per evaluation, their ratio, the largest absolute
// difference between the outputs; over several files also the median and minimum speed-up (and
// the minimum per kind of inference). fuzzylite reads an FLL file through its own FllImporter.
//
// Times are the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), so that other processes on a
// shared machine do not count; the wall-clock medians are reported as well
// (native_wall_ns_per_eval, fuzzylite_wall_ns_per_eval).
// One file: --json prints one object (rulebase, evaluations, native_ns_per_eval,
// fuzzylite_ns_per_eval, speedup, max_abs_diff, ...). Several: {"records": [one such object
// per file], "median_speedup", "min_speedup", "min_speedup_by_kind", "max_abs_diff", ...}.
//
// --c adds the C that `fuzzynav export c` writes, built by the system's C compiler ($CC, cc,
// gcc, clang; -std=c99 -O2) and timed against the native engine on the same inputs, in a second
// interleaved run (export_c/benchmark.hpp): c_ns_per_eval, c_speedup_vs_native (that run's
// native time over it), c_speedup_vs_fuzzylite (speedup x c_speedup_vs_native: each ratio is
// measured within one run, so a change of load between the two runs cancels),
// c_max_abs_diff (against the engine), c_nan_mismatches, c_compiler.
#include <CLI/App.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "apps/rulebase_loader.hpp"
#include "export_c/benchmark.hpp"
#include "export_c/export_c.hpp"
#include "fuzzy_engine/benchmark.hpp"
#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"

namespace fuzzynav::app {
namespace {

struct BenchOptions {
  std::vector<std::string> rulebases;
  bool json = false;
  long n = 20000;
  std::uint64_t seed = 1;
  bool c = false;
};

// --n: the input vectors are held in memory (8 bytes per input each) and both engines evaluate
// all of them; a million takes seconds and is far more than the timing needs.
constexpr long kMaxN = 1'000'000;

struct FileRecord {
  std::string path;
  fuzzy::BenchmarkRecord record;
  std::optional<export_c::CBenchmarkRecord> c;  // --c
  // fuzzylite / native from the first run times native / C from the second: each ratio measured
  // within one interleaved run, so that a change of machine load between the runs cancels.
  double c_speedup_vs_fuzzylite() const { return c ? record.speedup * c->speedup_vs_native : 0.0; }
};

// Files first as given; a directory's rulebases sorted by path.
std::vector<std::string> expand(const std::vector<std::string>& arguments) {
  std::vector<std::string> files;
  for (const std::string& argument : arguments) {
    std::error_code error;
    if (!std::filesystem::is_directory(argument, error)) {
      files.push_back(argument);
      continue;
    }
    std::vector<std::string> found;
    for (auto it = std::filesystem::recursive_directory_iterator(argument, error);
         !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
      const std::string extension = it->path().extension().string();
      if (it->is_regular_file(error) && (extension == ".fll" || extension == ".fcl" || extension == ".fis"))
        found.push_back(it->path().string());
    }
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

nlohmann::ordered_json to_json(const FileRecord& f, std::uint64_t seed) {
  const fuzzy::BenchmarkRecord& r = f.record;
  nlohmann::ordered_json doc = {{"rulebase", f.path},
                                {"kind", r.kind},
                                {"inputs", r.inputs},
                                {"outputs", r.outputs},
                                {"terms", r.terms},
                                {"rules", r.rules},
                                {"evaluations", r.evaluations},
                                {"batch", r.batch},
                                {"seed", seed},
                                {"native_ns_per_eval", r.native_ns},
                                {"fuzzylite_ns_per_eval", r.fuzzylite_ns},
                                {"speedup", r.speedup}};
  doc["max_abs_diff"] =
      r.max_abs_diff ? nlohmann::ordered_json(*r.max_abs_diff) : nlohmann::ordered_json(nullptr);
  doc["nan_mismatches"] = r.nan_mismatches;
  if (!r.max_abs_diff) doc["compared"] = "no: MATLAB/Octave semantics (fuzzylite evaluates its own)";
  doc["clock"] = "thread CPU time";
  doc["native_wall_ns_per_eval"] = r.native_wall_ns;
  doc["fuzzylite_wall_ns_per_eval"] = r.fuzzylite_wall_ns;
  if (f.c) {
    doc["c_ns_per_eval"] = f.c->c_ns;
    doc["c_native_ns_per_eval"] = f.c->native_ns;
    doc["c_speedup_vs_fuzzylite"] = f.c_speedup_vs_fuzzylite();
    doc["c_speedup_vs_native"] = f.c->speedup_vs_native;
    doc["c_max_abs_diff"] = f.c->max_abs_diff;
    doc["c_nan_mismatches"] = f.c->nan_mismatches;
    doc["c_batch"] = f.c->batch;
    doc["c_wall_ns_per_eval"] = f.c->c_wall_ns;
    doc["c_compiler"] = f.c->compiler;
  }
  return doc;
}

int run_bench(const BenchOptions& options) {
  if (options.n < 1 || options.n > kMaxN)
    throw UsageError{"--n must be from 1 to " + std::to_string(kMaxN) + ", got " + std::to_string(options.n)};
  const std::vector<std::string> files = expand(options.rulebases);
  if (files.empty()) {
    std::cerr << "fuzzynav bench-engine: error: no rulebase (.fll, .fcl, .fis) in "
              << options.rulebases.front() << "\n";
    return kFailure;
  }
  fuzzy::BenchmarkOptions bench;
  bench.evaluations = options.n;
  bench.seed = options.seed;
  std::vector<FileRecord> records;
  bool failed = false;
  const bool several = files.size() > 1;
  if (several && !options.json) {
    std::printf("%-60s %-12s %5s %5s %10s %12s %8s %10s", "rulebase", "kind", "terms", "rules", "native ns",
                "fuzzylite ns", "speedup", "max diff");
    if (options.c) std::printf(" %8s %8s %8s %10s", "C ns", "C vs fl", "C vs nat", "C diff");
    std::printf("\n");
  }
  for (const std::string& file : files) {
    const auto rulebase = load_rulebase_or_report(file, std::cerr);
    if (!rulebase) {
      failed = true;
      continue;
    }
    FileRecord f{file, {}, std::nullopt};
    try {
      f.record = fuzzy::benchmark_against_fuzzylite(*rulebase->model,
                                                    rulebase->format == "fll" ? rulebase->text : "", bench);
    } catch (const std::exception& e) {
      std::cerr << "fuzzynav bench-engine: error: " << file << ": " << e.what() << "\n";
      failed = true;
      continue;
    }
    if (f.record.fuzzylite_threw) {
      std::cerr << "fuzzynav bench-engine: error: fuzzylite threw while evaluating " << file << "\n";
      failed = true;
      continue;
    }
    if (options.c) {
      export_c::CBenchmarkOptions c_options;
      c_options.evaluations = options.n;
      c_options.seed = options.seed;
      try {
        f.c = export_c::benchmark_exported_c(*rulebase->model, c_options);
      } catch (const std::exception& e) {
        // The file keeps its native and fuzzylite figures (and its place in the medians); only
        // its C columns stay empty, and the exit status says something failed.
        std::cerr << "fuzzynav bench-engine: error: " << file << ": --c: " << e.what() << "\n";
        failed = true;
      }
    }
    if (several && !options.json) {
      char diff[32];
      if (f.record.max_abs_diff)
        std::snprintf(diff, sizeof diff, "%.3g", *f.record.max_abs_diff);
      else
        std::snprintf(diff, sizeof diff, "-");
      std::printf("%-60s %-12s %5zu %5zu %10.1f %12.1f %8.1f %10s", file.c_str(), f.record.kind.c_str(),
                  f.record.terms, f.record.rules, f.record.native_ns, f.record.fuzzylite_ns, f.record.speedup,
                  diff);
      if (f.c)
        std::printf(" %8.1f %8.1f %8.2f %10.3g", f.c->c_ns, f.c_speedup_vs_fuzzylite(),
                    f.c->speedup_vs_native, f.c->max_abs_diff);
      std::printf("\n");
      std::fflush(stdout);
    }
    records.push_back(std::move(f));
  }
  if (records.empty()) return kFailure;

  if (!several) {
    const FileRecord& f = records.front();
    if (options.json) {
      std::cout << to_json(f, options.seed).dump(2) << "\n";
    } else {
      const fuzzy::BenchmarkRecord& r = f.record;
      std::printf("rulebase: %s (%zu inputs, %zu outputs, %zu rules, %s)\n", f.path.c_str(), r.inputs,
                  r.outputs, r.rules, r.kind.c_str());
      std::printf("evaluations: %ld, interleaved in batches of %ld\n", r.evaluations, r.batch);
      std::printf("native:       %10.1f ns/eval (thread CPU time, median over batches)\n", r.native_ns);
      std::printf("fuzzylite:    %10.1f ns/eval\n", r.fuzzylite_ns);
      std::printf("speedup:      %10.1f\n", r.speedup);
      if (r.max_abs_diff)
        std::printf("max_abs_diff: %10.3g (NaN mismatches: %ld)\n", *r.max_abs_diff, r.nan_mismatches);
      else
        std::printf("max_abs_diff:          - (MATLAB/Octave semantics: fuzzylite evaluates its own)\n");
      std::printf("wall clock:   %10.1f / %.1f ns/eval (native / fuzzylite)\n", r.native_wall_ns,
                  r.fuzzylite_wall_ns);
      if (f.c) {
        std::printf(
            "exported C:   %10.1f ns/eval (%s): %.1fx fuzzylite, %.2fx native (native %.1f ns in "
            "the same run)\n",
            f.c->c_ns, f.c->compiler.c_str(), f.c_speedup_vs_fuzzylite(), f.c->speedup_vs_native,
            f.c->native_ns);
        std::printf("C vs native:  %10.3g max abs diff (NaN mismatches: %ld)\n", f.c->max_abs_diff,
                    f.c->nan_mismatches);
      }
    }
    return failed ? kFailure : kSuccess;
  }

  std::vector<double> speedups;
  std::map<std::string, double> min_by_kind;
  double max_abs_diff = 0.0, c_max_abs_diff = 0.0;
  long nan_mismatches = 0, c_nan_mismatches = 0;
  std::vector<double> c_vs_fuzzylite, c_vs_native;  // --c: the records whose export was timed
  for (const FileRecord& f : records) {
    if (f.c) {
      c_vs_fuzzylite.push_back(f.c_speedup_vs_fuzzylite());
      c_vs_native.push_back(f.c->speedup_vs_native);
      c_max_abs_diff = std::max(c_max_abs_diff, f.c->max_abs_diff);
      c_nan_mismatches += f.c->nan_mismatches;
    }
    speedups.push_back(f.record.speedup);
    auto [it, fresh] = min_by_kind.emplace(f.record.kind, f.record.speedup);
    if (!fresh) it->second = std::min(it->second, f.record.speedup);
    if (f.record.max_abs_diff) max_abs_diff = std::max(max_abs_diff, *f.record.max_abs_diff);
    nan_mismatches += f.record.nan_mismatches;
  }
  const double median_speedup = median(speedups);
  const double min_speedup = *std::min_element(speedups.begin(), speedups.end());
  if (options.json) {
    nlohmann::ordered_json doc;
    doc["records"] = nlohmann::ordered_json::array();
    for (const FileRecord& f : records) doc["records"].push_back(to_json(f, options.seed));
    doc["files"] = records.size();
    doc["median_speedup"] = median_speedup;
    doc["min_speedup"] = min_speedup;
    doc["min_speedup_by_kind"] = min_by_kind;
    doc["max_abs_diff"] = max_abs_diff;
    doc["nan_mismatches"] = nan_mismatches;
    if (options.c && !c_vs_fuzzylite.empty()) {
      doc["c_median_speedup_vs_fuzzylite"] = median(c_vs_fuzzylite);
      doc["c_min_speedup_vs_fuzzylite"] = *std::min_element(c_vs_fuzzylite.begin(), c_vs_fuzzylite.end());
      doc["c_median_speedup_vs_native"] = median(c_vs_native);
      doc["c_min_speedup_vs_native"] = *std::min_element(c_vs_native.begin(), c_vs_native.end());
      doc["c_max_abs_diff"] = c_max_abs_diff;
      doc["c_nan_mismatches"] = c_nan_mismatches;
    }
    std::cout << doc.dump(2) << "\n";
  } else {
    std::printf("%zu rulebases: median speedup %.1f, minimum %.1f", records.size(), median_speedup,
                min_speedup);
    for (const auto& [kind, value] : min_by_kind) std::printf("; %s minimum %.1f", kind.c_str(), value);
    std::printf("\nmax_abs_diff over the compared files: %.3g (NaN mismatches: %ld)\n", max_abs_diff,
                nan_mismatches);
    if (options.c && !c_vs_fuzzylite.empty())
      std::printf(
          "exported C: median %.1fx fuzzylite (minimum %.1fx), median %.2fx native (minimum %.2fx); "
          "max abs diff vs native %.3g (NaN mismatches: %ld)\n",
          median(c_vs_fuzzylite), *std::min_element(c_vs_fuzzylite.begin(), c_vs_fuzzylite.end()),
          median(c_vs_native), *std::min_element(c_vs_native.begin(), c_vs_native.end()), c_max_abs_diff,
          c_nan_mismatches);
  }
  return failed ? kFailure : kSuccess;
}

const CommandRegistration registration{Command{
    "bench-engine", "Time the native engine against fuzzylite on the same random inputs (speedup, max diff)",
    80, [](CLI::App& sub) -> Runner {
      auto options = std::make_shared<BenchOptions>();
      sub.add_option(
             "rulebase", options->rulebases,
             "Rulebase files (.fll, .json, .fis, .fcl), or directories (every .fll, .fcl, .fis in them)")
          ->required();
      sub.add_flag(
          "--json", options->json,
          "Print JSON: native_ns_per_eval, fuzzylite_ns_per_eval, speedup, max_abs_diff, ... (several "
          "files: a list of records with the median and minimum speedup)");
      sub.add_option("--n", options->n,
                     "Number of random input vectors per file, 1 to 1000000 (default 20000)")
          ->check(whole_number(1, kMaxN));
      sub.add_option("--seed", options->seed, "Seed of the random inputs, a whole number >= 0 (default 1)")
          ->check(whole_number());
      sub.add_flag(
          "--c", options->c,
          "Also time the C that `fuzzynav export c` writes (built by $CC, cc, gcc or clang, -std=c99 "
          "-O2) against the engine: c_ns_per_eval, c_speedup_vs_fuzzylite, c_speedup_vs_native");
      return [options] { return run_bench(*options); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
