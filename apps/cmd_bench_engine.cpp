// fuzzynav bench-engine: the native engine against fuzzylite 6 on the same random inputs.
//
//   fuzzynav bench-engine RULEBASE [--json] [--n N] [--seed S]
//
// N random input vectors (uniform over each input's range) are evaluated by both engines in
// the same run, interleaved batch by batch (a batch with the native engine, the same batch
// with fuzzylite, the next batch ...), so that both see the same machine load. Reported:
// the median over batches of the time per evaluation of each engine, their ratio, and the
// largest absolute difference between their outputs. fuzzylite reads the rulebase through its
// own FllImporter when the file is FLL.
//
// Times are the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), so that other processes on a
// shared machine do not count; the wall-clock medians are reported as well
// (native_wall_ns_per_eval, fuzzylite_wall_ns_per_eval).
#include <CLI/CLI.hpp>
#include <fl/Headers.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <time.h>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "apps/rulebase_loader.hpp"
#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"

namespace fuzzynav::app {
namespace {

struct BenchOptions {
  std::string rulebase;
  bool json = false;
  long n = 20000;
  std::uint64_t seed = 1;
};

constexpr long kBatch = 200;  // evaluations per timed batch (one engine)
// --n: the input vectors are held in memory (8 bytes per input each) and both engines evaluate
// all of them; a million takes seconds and is far more than the timing needs.
constexpr long kMaxN = 1'000'000;

double thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e9 + static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

int run_bench(const BenchOptions& options) {
  if (options.n < 1 || options.n > kMaxN)
    throw UsageError{"--n must be from 1 to " + std::to_string(kMaxN) + ", got " + std::to_string(options.n)};
  const auto rulebase = load_rulebase_or_report(options.rulebase, std::cerr);
  if (!rulebase) return kFailure;
  const fuzzy::EngineModel& model = *rulebase->model;

  const fuzzy::Engine engine = fuzzy::compile(model);
  fuzzy::Workspace workspace(engine);
  const fuzzy::FuzzyliteEngine reference = rulebase->format == "fll"
                                               ? fuzzy::fuzzylite_from_fll(rulebase->text, rulebase->path)
                                               : fuzzy::fuzzylite_from_model(model);
  const std::size_t inputs = engine.input_count(), outputs = engine.output_count();

  // All inputs up front, so that the timed loops do nothing else.
  std::mt19937_64 rng(options.seed);
  const auto n = static_cast<std::size_t>(options.n);
  std::vector<double> x(n * inputs);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < inputs; ++i) {
      double lo = model.inputs[i].minimum, hi = model.inputs[i].maximum;
      if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) lo = -1.0, hi = 1.0;
      x[k * inputs + i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
  std::vector<double> native_out(n * outputs), reference_out(n * outputs);
  std::vector<fl::InputVariable*> fl_inputs(reference->inputVariables().begin(),
                                            reference->inputVariables().end());
  std::vector<fl::OutputVariable*> fl_outputs(reference->outputVariables().begin(),
                                              reference->outputVariables().end());

  using Clock = std::chrono::steady_clock;
  std::vector<double> native_ns, reference_ns, native_wall_ns, reference_wall_ns;
  bool reference_failed = false;
  for (std::size_t begin = 0; begin < n; begin += kBatch) {
    const std::size_t end = std::min(n, begin + static_cast<std::size_t>(kBatch));
    const double c0 = thread_cpu_ns();
    const auto t0 = Clock::now();
    for (std::size_t k = begin; k < end; ++k)
      fuzzy::evaluate(engine, std::span<const double>(x.data() + k * inputs, inputs), workspace,
                      std::span<double>(native_out.data() + k * outputs, outputs));
    const auto t1 = Clock::now();
    const double c1 = thread_cpu_ns();
    for (std::size_t k = begin; k < end; ++k) {
      for (std::size_t i = 0; i < inputs; ++i) fl_inputs[i]->setValue(x[k * inputs + i]);
      try {
        reference->process();
      } catch (const std::exception&) {
        reference_failed = true;
      }
      for (std::size_t o = 0; o < outputs; ++o) reference_out[k * outputs + o] = fl_outputs[o]->getValue();
    }
    const auto t2 = Clock::now();
    const double c2 = thread_cpu_ns();
    const double count = static_cast<double>(end - begin);
    native_ns.push_back((c1 - c0) / count);
    reference_ns.push_back((c2 - c1) / count);
    native_wall_ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / count);
    reference_wall_ns.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / count);
  }
  if (reference_failed) {
    std::cerr << "fuzzynav bench-engine: error: fuzzylite threw while evaluating " << options.rulebase
              << "\n";
    return kFailure;
  }

  double max_abs_diff = 0.0;
  long nan_mismatches = 0;
  for (std::size_t k = 0; k < n * outputs; ++k) {
    const double a = native_out[k], b = reference_out[k];
    if (std::isnan(a) || std::isnan(b)) {
      nan_mismatches += std::isnan(a) != std::isnan(b);
      continue;
    }
    max_abs_diff = std::max(max_abs_diff, a == b ? 0.0 : std::fabs(a - b));
  }
  const double native = median(native_ns), fuzzylite = median(reference_ns);
  const double speedup = fuzzylite / native;

  if (options.json) {
    nlohmann::ordered_json doc = {{"rulebase", options.rulebase},
                                  {"evaluations", n},
                                  {"batch", kBatch},
                                  {"seed", options.seed},
                                  {"native_ns_per_eval", native},
                                  {"fuzzylite_ns_per_eval", fuzzylite},
                                  {"speedup", speedup},
                                  {"max_abs_diff", max_abs_diff},
                                  {"nan_mismatches", nan_mismatches},
                                  {"clock", "thread CPU time"},
                                  {"native_wall_ns_per_eval", median(native_wall_ns)},
                                  {"fuzzylite_wall_ns_per_eval", median(reference_wall_ns)}};
    std::cout << doc.dump(2) << "\n";
  } else {
    char line[256];
    std::printf("rulebase: %s (%zu inputs, %zu outputs, %zu rules)\n", options.rulebase.c_str(), inputs,
                outputs, engine.rule_count());
    std::printf("evaluations: %zu, interleaved in batches of %ld\n", n, kBatch);
    std::snprintf(line, sizeof line, "native:       %10.1f ns/eval (thread CPU time, median over batches)\n",
                  native);
    std::cout << line;
    std::snprintf(line, sizeof line, "fuzzylite:    %10.1f ns/eval\n", fuzzylite);
    std::cout << line;
    std::snprintf(line, sizeof line, "speedup:      %10.1f\n", speedup);
    std::cout << line;
    std::snprintf(line, sizeof line, "max_abs_diff: %10.3g (NaN mismatches: %ld)\n", max_abs_diff,
                  nan_mismatches);
    std::cout << line;
    std::snprintf(line, sizeof line, "wall clock:   %10.1f / %.1f ns/eval (native / fuzzylite)\n",
                  median(native_wall_ns), median(reference_wall_ns));
    std::cout << line;
  }
  return kSuccess;
}

const CommandRegistration registration{Command{
    "bench-engine", "Time the native engine against fuzzylite on the same random inputs (speedup, max diff)",
    80, [](CLI::App& sub) -> Runner {
      auto options = std::make_shared<BenchOptions>();
      sub.add_option("rulebase", options->rulebase, "Rulebase file (.fll, .json, .fis, .fcl)")->required();
      sub.add_flag("--json", options->json,
                   "Print JSON: native_ns_per_eval, fuzzylite_ns_per_eval, speedup, max_abs_diff, ...");
      sub.add_option("--n", options->n, "Number of random input vectors, 1 to 1000000 (default 20000)")
          ->check(whole_number(1, kMaxN));
      sub.add_option("--seed", options->seed, "Seed of the random inputs, a whole number >= 0 (default 1)")
          ->check(whole_number());
      return [options] { return run_bench(*options); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
