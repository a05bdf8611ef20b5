// SPDX-License-Identifier: GPL-3.0-or-later
// Google Benchmark: the native engine against fuzzylite 6 on the paper's navigator
// (rulebases/rodic_mester.fll: 6 inputs, 13 rules, Gaussian terms, Centroid 100) and on engines
// of the corpus (tests/corpus/), one evaluation at a time and in batches (evaluate_batch).
// Both evaluate the same 1024 random input vectors, cycled.
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <fstream>
#include <memory>
#include <string>
#include <random>
#include <sstream>
#include <vector>

#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"

namespace fz = fuzzynav::fuzzy;

namespace {

std::string read(const char* path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Fixture {
  fz::FuzzyliteEngine reference;
  fz::EngineModel model;
  std::vector<std::vector<double>> inputs;

  explicit Fixture(const char* path) : reference(fz::fuzzylite_from_fll(read(path), path)) {
    model = fz::model_from_fuzzylite(*reference);
    std::mt19937_64 rng(1);
    for (int k = 0; k < 1024; ++k) {
      std::vector<double> x;
      for (const auto& in : model.inputs)
        x.push_back(std::uniform_real_distribution<double>(in.minimum, in.maximum)(rng));
      inputs.push_back(std::move(x));
    }
  }
};

Fixture& paper() {
  static Fixture fixture(FUZZYNAV_SOURCE_DIR "/rulebases/rodic_mester.fll");
  return fixture;
}

void BM_native_rodic_mester(benchmark::State& state) {
  Fixture& f = paper();
  const fz::Engine engine = fz::compile(f.model);
  fz::Workspace workspace(engine);
  std::vector<double> outputs(engine.output_count());
  std::size_t k = 0;
  for (auto _ : state) {
    fz::evaluate(engine, f.inputs[k++ & 1023], workspace, outputs);
    benchmark::DoNotOptimize(outputs.data());
  }
}
BENCHMARK(BM_native_rodic_mester);

void BM_fuzzylite_rodic_mester(benchmark::State& state) {
  Fixture& f = paper();
  fl::Engine& engine = *f.reference;
  std::size_t k = 0;
  double sink = 0.0;
  for (auto _ : state) {
    const auto& x = f.inputs[k++ & 1023];
    for (std::size_t i = 0; i < x.size(); ++i) engine.getInputVariable(i)->setValue(x[i]);
    engine.process();
    sink += engine.getOutputVariable(0)->getValue();
  }
  benchmark::DoNotOptimize(sink);
}
BENCHMARK(BM_fuzzylite_rodic_mester);

void BM_compile_rodic_mester(benchmark::State& state) {
  Fixture& f = paper();
  for (auto _ : state) benchmark::DoNotOptimize(fz::compile(f.model));
}
BENCHMARK(BM_compile_rodic_mester);

// ---- the corpus (tests/corpus/SOURCES.md): a Takagi-Sugeno, a Tsukamoto and Mamdani engines
// of every shape, one evaluation at a time and in batches of 256 rows (evaluate_batch).

const char* const kCorpus[] = {
    "tests/corpus/fll/fuzzylite_ts_SimpleDimmer.fll",
    "tests/corpus/fll/fuzzylite_ts_matlab_sugeno1.fll",
    "tests/corpus/fll/fuzzylite_ts_matlab_invkine1.fll",
    "tests/corpus/fll/fuzzylite_tsukamoto_tsukamoto.fll",
    "tests/corpus/fll/fuzzylite_mamdani_ObstacleAvoidance.fll",
    "tests/corpus/fll/fuzzylite_mamdani_matlab_tipper.fll",
    "tests/corpus/fll/fuzzylite_mamdani_Laundry.fll",
    "tests/corpus/fll/fuzzylite_mamdani_octave_investment_portfolio.fll",
    "tests/corpus/fll/fuzzylite_mamdani_octave_mamdani_tip_calculator.fll",
    "tests/corpus/fll/fuzzylite_mamdani_SimpleDimmerChained.fll",
    "tests/corpus/fll/fuzzylite_ts_approximation.fll",
};

Fixture& corpus(std::size_t index) {
  static std::vector<std::unique_ptr<Fixture>> fixtures(std::size(kCorpus));
  if (!fixtures[index])
    fixtures[index] =
        std::make_unique<Fixture>((std::string(FUZZYNAV_SOURCE_DIR "/") + kCorpus[index]).c_str());
  return *fixtures[index];
}

std::string short_name(std::size_t index) {
  std::string name = kCorpus[index];
  name = name.substr(name.rfind('/') + 1);
  return name.substr(0, name.find('.'));
}

void native_one(benchmark::State& state, std::size_t index) {
  Fixture& f = corpus(index);
  const fz::Engine engine = fz::compile(f.model);
  fz::Workspace workspace(engine);
  std::vector<double> outputs(engine.output_count());
  std::size_t k = 0;
  for (auto _ : state) {
    fz::evaluate(engine, f.inputs[k++ & 1023], workspace, outputs);
    benchmark::DoNotOptimize(outputs.data());
  }
  state.SetItemsProcessed(state.iterations());
}

// Rows per call: the batch API must be at least as fast per row as single evaluations.
constexpr std::size_t kRows = 256;

void native_batch(benchmark::State& state, std::size_t index) {
  Fixture& f = corpus(index);
  const fz::Engine engine = fz::compile(f.model);
  fz::Workspace workspace(engine);
  const std::size_t ni = engine.input_count(), no = engine.output_count();
  std::vector<double> inputs;
  for (std::size_t r = 0; r < 1024; ++r) inputs.insert(inputs.end(), f.inputs[r].begin(), f.inputs[r].end());
  std::vector<double> outputs(kRows * no);
  std::size_t block = 0;
  for (auto _ : state) {
    fz::evaluate_batch(engine,
                       std::span<const double>(inputs).subspan((block++ & 3) * kRows * ni, kRows * ni),
                       workspace, outputs);
    benchmark::DoNotOptimize(outputs.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kRows));
}

void fuzzylite_one(benchmark::State& state, std::size_t index) {
  Fixture& f = corpus(index);
  fl::Engine& engine = *f.reference;
  std::size_t k = 0;
  double sink = 0.0;
  for (auto _ : state) {
    const auto& x = f.inputs[k++ & 1023];
    for (std::size_t i = 0; i < x.size(); ++i) engine.getInputVariable(i)->setValue(x[i]);
    engine.process();
    sink += engine.getOutputVariable(0)->getValue();
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations());
}

const bool kRegistered = [] {
  for (std::size_t i = 0; i < std::size(kCorpus); ++i) {
    benchmark::RegisterBenchmark(("BM_native/" + short_name(i)).c_str(), native_one, i);
    benchmark::RegisterBenchmark(("BM_native_batch/" + short_name(i)).c_str(), native_batch, i);
    benchmark::RegisterBenchmark(("BM_fuzzylite/" + short_name(i)).c_str(), fuzzylite_one, i);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
