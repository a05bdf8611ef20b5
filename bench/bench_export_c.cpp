// SPDX-License-Identifier: GPL-3.0-or-later
// A rulebase three ways, in one run: the C that our own `fuzzynav export c` wrote at build time
// (double and --float, compiled as C99 with the build's flags: bench/CMakeLists.txt), the native
// engine, and fuzzylite 6 (reading the FLL file with its own importer). Issue 17's target, on the
// paper's navigator (rulebases/rodic_mester.fll, the default): the C at least 100x fuzzylite and
// faster than the engine. Also built in: fuzzylite's approximation example (Function terms over
// an input and over outputs) and its chained dimmer (chained inference), both from tests/corpus.
//
//   build/bin/bench_export_c [--rulebase rodic_mester|approximation|dimmer_chained|all]
//                            [--n N] [--seed S]
//
// N random input vectors (uniform over each input's range) are evaluated by each evaluator,
// interleaved batch by batch (a batch of 200 with the C code, the same batch with the engine,
// with the float C code, with fuzzylite, the next batch ...), so that all see the same machine
// load. Reported (JSON on stdout): the median over batches of the thread CPU time per evaluation
// of each, the ratios, and the largest differences between their outputs (absolute, and for the
// float code relative to each output's range width).
#include <fl/Headers.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <time.h>

#include "dsl/rulebase.hpp"
#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"
#include "approximation.h"
#include "approximation_float.h"
#include "dimmer_chained.h"
#include "dimmer_chained_float.h"
#include "rodic_mester.h"
#include "rodic_mester_float.h"

namespace fz = fuzzynav::fuzzy;

namespace {

constexpr long kBatch = 200;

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

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int usage() {
  std::fprintf(stderr,
               "usage: bench_export_c [--rulebase rodic_mester|approximation|dimmer_chained|all] [--n N] "
               "[--seed S]   (N >= %ld)\n",
               kBatch);
  return 2;
}

// One exported controller: its state, set up by NAME_init, and NAME_evaluate_state, called
// directly (template parameters) so that the timed loop has no indirection.
template <typename State, void (*Init)(State*), int (*Evaluate)(State*, const double*, double*)>
struct Exported {
  State state;
  Exported() { Init(&state); }
  void run(const double* x, double* y, std::size_t begin, std::size_t end, std::size_t ni, std::size_t no) {
    for (std::size_t k = begin; k < end; ++k) Evaluate(&state, x + k * ni, y + k * no);
  }
};

// The rulebase at `relative` (to the source tree) timed four ways; a JSON object on stdout.
// Returns the number of NaN mismatches (0 when every evaluator agrees on NaN).
template <typename C, typename CFloat>
long bench(const std::string& relative, std::size_t kInputs, std::size_t kOutputs, long n, unsigned long seed,
           bool last) {
  const std::string path = FUZZYNAV_SOURCE_DIR "/" + relative;
  const fuzzynav::dsl::LoadResult loaded = fuzzynav::dsl::load_rulebase(path);
  if (!loaded.model) {
    std::fprintf(stderr, "bench_export_c: cannot load %s\n", path.c_str());
    return -1;
  }
  const fz::EngineModel& model = *loaded.model;
  const fz::Engine engine = fz::compile(model);
  fz::Workspace workspace(engine);
  const fz::FuzzyliteEngine reference = fz::fuzzylite_from_fll(read_file(path), path);
  if (engine.input_count() != kInputs || engine.output_count() != kOutputs) {
    std::fprintf(stderr, "bench_export_c: the generated code does not match %s (rebuild)\n", path.c_str());
    return -1;
  }

  std::mt19937_64 rng(seed);
  const auto count = static_cast<std::size_t>(n / kBatch * kBatch);
  std::vector<double> x(count * kInputs);
  for (std::size_t k = 0; k < count; ++k)
    for (std::size_t i = 0; i < kInputs; ++i)
      x[k * kInputs + i] =
          std::uniform_real_distribution<double>(model.inputs[i].minimum, model.inputs[i].maximum)(rng);
  std::vector<double> y_c(count * kOutputs), y_native(count * kOutputs), y_float(count * kOutputs),
      y_fl(count * kOutputs);

  std::vector<double> t_c, t_native, t_float, t_fl;
  C exported;
  CFloat exported_float;
  for (std::size_t begin = 0; begin < count; begin += kBatch) {
    const std::size_t end = begin + kBatch;
    double t0 = thread_cpu_ns();
    exported.run(x.data(), y_c.data(), begin, end, kInputs, kOutputs);
    double t1 = thread_cpu_ns();
    t_c.push_back((t1 - t0) / kBatch);
    t0 = thread_cpu_ns();
    for (std::size_t k = begin; k < end; ++k)
      fz::evaluate(engine, std::span<const double>(&x[k * kInputs], kInputs), workspace,
                   std::span<double>(&y_native[k * kOutputs], kOutputs));
    t1 = thread_cpu_ns();
    t_native.push_back((t1 - t0) / kBatch);
    t0 = thread_cpu_ns();
    exported_float.run(x.data(), y_float.data(), begin, end, kInputs, kOutputs);
    t1 = thread_cpu_ns();
    t_float.push_back((t1 - t0) / kBatch);
    t0 = thread_cpu_ns();
    for (std::size_t k = begin; k < end; ++k) {
      for (std::size_t i = 0; i < kInputs; ++i) reference->getInputVariable(i)->setValue(x[k * kInputs + i]);
      reference->process();
      for (std::size_t o = 0; o < kOutputs; ++o)
        y_fl[k * kOutputs + o] = reference->getOutputVariable(o)->getValue();
    }
    t1 = thread_cpu_ns();
    t_fl.push_back((t1 - t0) / kBatch);
  }

  // Differences: NaN must match NaN; the float code's relative to each output's range width.
  double c_vs_native = 0.0, c_vs_fuzzylite = 0.0, float_vs_native = 0.0;
  long nan_mismatches = 0;
  for (std::size_t k = 0; k < count * kOutputs; ++k) {
    const double width = model.outputs[k % kOutputs].maximum - model.outputs[k % kOutputs].minimum;
    if (std::isnan(y_c[k]) != std::isnan(y_native[k]) || std::isnan(y_c[k]) != std::isnan(y_fl[k])) {
      ++nan_mismatches;
      continue;
    }
    if (std::isnan(y_c[k])) continue;
    c_vs_native = std::max(c_vs_native, std::fabs(y_c[k] - y_native[k]));
    c_vs_fuzzylite = std::max(c_vs_fuzzylite, std::fabs(y_c[k] - y_fl[k]));
    if (!std::isnan(y_float[k]))
      float_vs_native = std::max(float_vs_native, std::fabs(y_float[k] - y_native[k]) / width);
  }
  const double c = median(t_c), native = median(t_native), single = median(t_float), fl = median(t_fl);
  std::printf(
      "  {\n    \"rulebase\": \"%s\",\n    \"evaluations\": %zu,\n    \"batch\": %ld,\n"
      "    \"seed\": %lu,\n    \"clock\": \"thread CPU time, median over batches\",\n"
      "    \"c_ns_per_eval\": %.1f,\n    \"c_float_ns_per_eval\": %.1f,\n    \"native_ns_per_eval\": %.1f,\n"
      "    \"fuzzylite_ns_per_eval\": %.1f,\n    \"c_speedup_vs_fuzzylite\": %.1f,\n"
      "    \"c_speedup_vs_native\": %.2f,\n    \"c_float_speedup_vs_fuzzylite\": %.1f,\n"
      "    \"native_speedup_vs_fuzzylite\": %.1f,\n    \"max_abs_diff_c_vs_native\": %.3g,\n"
      "    \"max_abs_diff_c_vs_fuzzylite\": %.3g,\n    \"max_diff_float_vs_native_per_range_width\": %.3g,\n"
      "    \"nan_mismatches\": %ld\n  }%s\n",
      relative.c_str(), count, kBatch, seed, c, single, native, fl, fl / c, native / c, fl / single,
      fl / native, c_vs_native, c_vs_fuzzylite, float_vs_native, nan_mismatches, last ? "" : ",");
  return nan_mismatches;
}

}  // namespace

int main(int argc, char** argv) {
  long n = 20000;
  unsigned long seed = 1;
  std::string which = "rodic_mester";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--rulebase" && i + 1 < argc) {
      which = argv[++i];
      if (which != "rodic_mester" && which != "approximation" && which != "dimmer_chained" && which != "all")
        return usage();
    } else if ((arg == "--n" || arg == "--seed") && i + 1 < argc) {
      char* end = nullptr;
      const long value = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || value < (arg == "--n" ? kBatch : 0)) return usage();
      if (arg == "--n")
        n = value;
      else
        seed = static_cast<unsigned long>(value);
    } else {
      return usage();
    }
  }
  using RodicMester = Exported<rodic_mester_state, rodic_mester_init, rodic_mester_evaluate_state>;
  using RodicMesterFloat =
      Exported<rodic_mester_float_state, rodic_mester_float_init, rodic_mester_float_evaluate_state>;
  using Approximation = Exported<approximation_state, approximation_init, approximation_evaluate_state>;
  using ApproximationFloat =
      Exported<approximation_float_state, approximation_float_init, approximation_float_evaluate_state>;
  using Dimmer = Exported<dimmer_chained_state, dimmer_chained_init, dimmer_chained_evaluate_state>;
  using DimmerFloat =
      Exported<dimmer_chained_float_state, dimmer_chained_float_init, dimmer_chained_float_evaluate_state>;
  const bool all = which == "all";
  long mismatches = 0;
  if (all) std::printf("[\n");  // one object per rulebase; an array of them with `all`
  if (all || which == "rodic_mester") {
    const long m = bench<RodicMester, RodicMesterFloat>(
        "rulebases/rodic_mester.fll", RODIC_MESTER_INPUT_COUNT, RODIC_MESTER_OUTPUT_COUNT, n, seed, !all);
    if (m < 0) return 1;
    mismatches += m;
  }
  if (all || which == "approximation") {
    const long m = bench<Approximation, ApproximationFloat>("tests/corpus/fll/fuzzylite_ts_approximation.fll",
                                                            APPROXIMATION_INPUT_COUNT,
                                                            APPROXIMATION_OUTPUT_COUNT, n, seed, !all);
    if (m < 0) return 1;
    mismatches += m;
  }
  if (all || which == "dimmer_chained") {
    const long m =
        bench<Dimmer, DimmerFloat>("tests/corpus/fll/fuzzylite_mamdani_SimpleDimmerChained.fll",
                                   DIMMER_CHAINED_INPUT_COUNT, DIMMER_CHAINED_OUTPUT_COUNT, n, seed, true);
    if (m < 0) return 1;
    mismatches += m;
  }
  if (all) std::printf("]\n");
  return mismatches == 0 ? 0 : 1;
}
