// SPDX-License-Identifier: GPL-3.0-or-later
// bench-engine's measurement: N random input vectors (uniform over each input's range) are
// evaluated by both engines interleaved in batches (a batch natively, the same batch with
// fuzzylite's process(), the next batch, ...), so both see the same machine load; reported are
// the medians over batches of the thread CPU time per evaluation (other processes on a shared
// machine do not count), their ratio, and the largest difference between the outputs.
#include "fuzzy_engine/benchmark.hpp"

#include <fl/Headers.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"
#include "fuzzy_engine/membership.hpp"

namespace fuzzynav::fuzzy {
namespace {

double thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e9 + static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

bool weighted(const OutputVariable& out) {
  return out.defuzzifier && (out.defuzzifier->kind == DefuzzifierKind::WeightedAverage ||
                             out.defuzzifier->kind == DefuzzifierKind::WeightedSum);
}

}  // namespace

std::string inference_kind(const EngineModel& model) {
  bool mamdani = false, sugeno = false, tsukamoto = false;
  for (const OutputVariable& out : model.outputs) {
    if (!out.enabled || !out.defuzzifier) continue;
    if (!weighted(out)) {
      mamdani = true;
      continue;
    }
    for (const Term& term : out.terms) {
      const bool ts = std::holds_alternative<Constant>(term.shape) ||
                      std::holds_alternative<Linear>(term.shape) ||
                      std::holds_alternative<Function>(term.shape);
      (ts ? sugeno : tsukamoto) = true;
    }
  }
  const int kinds = int(mamdani) + int(sugeno) + int(tsukamoto);
  if (kinds > 1) return "hybrid";
  if (sugeno) return "TakagiSugeno";
  if (tsukamoto) return "Tsukamoto";
  return "Mamdani";
}

BenchmarkRecord benchmark_against_fuzzylite(const EngineModel& model, std::string_view fll_text,
                                            const BenchmarkOptions& options) {
  BenchmarkRecord record;
  record.kind = inference_kind(model);
  const Engine engine = compile(model);
  Workspace workspace(engine);
  const FuzzyliteEngine reference =
      fll_text.empty() ? fuzzylite_from_model(model) : fuzzylite_from_fll(fll_text, model.name);
  const std::size_t inputs = engine.input_count(), outputs = engine.output_count();
  record.inputs = inputs;
  record.outputs = outputs;
  record.rules = engine.rule_count();
  for (const auto& v : model.inputs) record.terms += v.terms.size();
  for (const auto& v : model.outputs) record.terms += v.terms.size();

  // All inputs up front, so that the timed loops do nothing else.
  std::mt19937_64 rng(options.seed);
  const auto n = static_cast<std::size_t>(std::max<long>(1, options.evaluations));
  record.evaluations = static_cast<long>(n);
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
  // Reading the thread CPU clock is a system call (about a microsecond on a virtual machine):
  // a batch of 200 evaluations of 5 ns would be 50% clock. A warm-up pass (untimed, then
  // discarded: the workspace is reset) sizes the batches so that a native batch takes at
  // least kBatchNs, keeping at least five batches for the median.
  constexpr double kBatchNs = 50'000.0;
  std::size_t batch = static_cast<std::size_t>(std::max<long>(1, options.batch));
  {
    const std::size_t warm = std::min<std::size_t>(n, 2048);
    const double w0 = thread_cpu_ns();
    for (std::size_t k = 0; k < warm; ++k)
      evaluate(engine, std::span<const double>(x.data() + k * inputs, inputs), workspace,
               std::span<double>(native_out.data() + k * outputs, outputs));
    const double per_eval = (thread_cpu_ns() - w0) / static_cast<double>(warm);
    workspace.reset();
    if (per_eval > 0) batch = std::max(batch, static_cast<std::size_t>(std::ceil(kBatchNs / per_eval)));
    batch = std::min(
        batch, std::max<std::size_t>(static_cast<std::size_t>(std::max<long>(1, options.batch)), n / 5));
  }
  record.batch = static_cast<long>(batch);
  for (std::size_t begin = 0; begin < n; begin += batch) {
    const std::size_t end = std::min(n, begin + batch);
    const double c0 = thread_cpu_ns();
    const auto t0 = Clock::now();
    for (std::size_t k = begin; k < end; ++k)
      evaluate(engine, std::span<const double>(x.data() + k * inputs, inputs), workspace,
               std::span<double>(native_out.data() + k * outputs, outputs));
    const auto t1 = Clock::now();
    const double c1 = thread_cpu_ns();
    for (std::size_t k = begin; k < end; ++k) {
      for (std::size_t i = 0; i < inputs; ++i) fl_inputs[i]->setValue(x[k * inputs + i]);
      try {
        reference->process();
      } catch (const std::exception&) {
        record.fuzzylite_threw = true;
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
  if (model.semantics == Semantics::Fuzzylite) {
    double max_abs_diff = 0.0;
    for (std::size_t k = 0; k < n * outputs; ++k) {
      const double a = native_out[k], b = reference_out[k];
      if (std::isnan(a) || std::isnan(b)) {
        record.nan_mismatches += std::isnan(a) != std::isnan(b);
        continue;
      }
      max_abs_diff = std::max(max_abs_diff, a == b ? 0.0 : std::fabs(a - b));
    }
    record.max_abs_diff = max_abs_diff;
  }
  record.native_ns = median(native_ns);
  record.fuzzylite_ns = median(reference_ns);
  record.native_wall_ns = median(native_wall_ns);
  record.fuzzylite_wall_ns = median(reference_wall_ns);
  record.speedup = record.native_ns > 0 ? record.fuzzylite_ns / record.native_ns : 0.0;
  return record;
}

}  // namespace fuzzynav::fuzzy
