// SPDX-License-Identifier: GPL-3.0-or-later
// Differential tests: the native engine against fuzzylite 6 on every rulebase in rulebases/
// and on randomly generated engines.
//
// Environment (for a wider sweep than CI's):
//   FUZZYNAV_DIFF_ENGINES=N   number of random engines (default 1000)
//   FUZZYNAV_DIFF_SEED=S      seed of the generator (default 20240611)
//   e.g. FUZZYNAV_DIFF_ENGINES=100000 FUZZYNAV_DIFF_SEED=7 build/bin/test_fuzzy_engine "[differential]"
#include <catch2/catch.hpp>
#include <fl/Headers.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <variant>

#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"
#include "random_model.hpp"

namespace fz = fuzzynav::fuzzy;
using fuzzynav::test::Rng;

namespace {

std::uint64_t env_or(const char* name, std::uint64_t fallback) {
  const char* value = std::getenv(name);
  return value && *value ? std::strtoull(value, nullptr, 10) : fallback;
}

// Outputs agree when both are NaN, or within 1e-9 of the output's range width: our Centroid
// sums in a different order (8 partial sums) than fuzzylite (one running sum), which changes
// the last bits; 1e-9 x width is the issue's acceptance bound and far above that noise.
// An infinite range (no width) only happens with NaN results, compared exactly.
bool agree(double ours, double theirs, double width) {
  if (std::isnan(ours) || std::isnan(theirs)) return std::isnan(ours) && std::isnan(theirs);
  if (ours == theirs) return true;
  const double tolerance = 1e-9 * (std::isfinite(width) && width > 0 ? width : 1.0);
  return std::fabs(ours - theirs) <= tolerance;
}

// The failing engine as FLL, with the inputs evaluated so far as comments; also written to
// build/differential_failure.fll to reproduce the case outside the test.
std::string describe(const fl::Engine& engine, const std::vector<std::vector<double>>& history) {
  std::ostringstream out;
  out.precision(17);
  out << fl::FllExporter().toString(&engine) << "\n# inputs, oldest first:\n";
  for (const auto& inputs : history) {
    out << "#";
    for (double x : inputs) out << ' ' << x;
    out << '\n';
  }
  std::ofstream(FUZZYNAV_BINARY_DIR "/differential_failure.fll") << out.str();
  return out.str();
}

struct Compared {
  int values = 0;  // output values compared
  int finite = 0;  // of which fuzzylite's was a number (not NaN)
  Compared& operator+=(const Compared& other) {
    values += other.values;
    finite += other.finite;
    return *this;
  }
};

// Evaluates `count` random input vectors in sequence (so lock-previous state carries over)
// on both engines.
Compared compare(const fz::EngineModel& model, fl::Engine& reference, Rng& rng, int count) {
  const fz::Engine engine = fz::compile(model);
  fz::Workspace workspace(engine);
  std::vector<double> outputs(engine.output_count());
  std::vector<std::vector<double>> history;
  Compared compared;
  for (int k = 0; k < count; ++k) {
    const std::vector<double> inputs = fuzzynav::test::random_inputs(rng, model);
    history.push_back(inputs);
    fz::evaluate(engine, inputs, workspace, outputs);
    for (std::size_t i = 0; i < inputs.size(); ++i) reference.getInputVariable(i)->setValue(inputs[i]);
    try {
      reference.process();
    } catch (const std::exception& e) {
      FAIL("fuzzylite threw: " << e.what() << "\n" << describe(reference, history));
    }
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      const double theirs = reference.getOutputVariable(o)->getValue();
      const double width = model.outputs[o].maximum - model.outputs[o].minimum;
      ++compared.values;
      compared.finite += !std::isnan(theirs);
      if (!agree(outputs[o], theirs, width)) {
        std::ostringstream what;
        what.precision(17);
        what << "output " << model.outputs[o].name << ": ours " << outputs[o] << ", fuzzylite " << theirs
             << " (difference " << outputs[o] - theirs << ")\n"
             << describe(reference, history);
        FAIL(what.str());
      }
    }
  }
  return compared;
}

}  // namespace

TEST_CASE("every rulebase in rulebases/ evaluates as in fuzzylite", "[differential][fuzzylite]") {
  fl::fuzzylite::setDecimals(17);  // full precision in failure messages
  int files = 0;
  Rng rng(42);
  for (const auto& entry : std::filesystem::directory_iterator(FUZZYNAV_SOURCE_DIR "/rulebases")) {
    if (entry.path().extension() != ".fll") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    INFO(entry.path().string());
    const auto reference = fz::fuzzylite_from_fll(text.str(), entry.path().string());
    const fz::EngineModel model = fz::model_from_fuzzylite(*reference);
    const Compared compared = compare(model, *reference, rng, 3000);
    CHECK(compared.finite > compared.values / 2);
    ++files;
  }
  CHECK(files >= 1);
}

TEST_CASE("random engines evaluate as in fuzzylite", "[differential][fuzzylite]") {
  fl::fuzzylite::setDecimals(17);
  const std::uint64_t seed = env_or("FUZZYNAV_DIFF_SEED", 20240611);
  const std::uint64_t engines = env_or("FUZZYNAV_DIFF_ENGINES", 1000);
  Rng rng(seed);
  Compared compared;
  for (std::uint64_t i = 0; i < engines; ++i) {
    const fz::EngineModel model = fuzzynav::test::random_engine(rng);
    INFO("seed " << seed << ", engine #" << i);
    const auto reference = fz::fuzzylite_from_model(model);
    compared += compare(model, *reference, rng, 12);
  }
  CHECK(compared.values >= static_cast<int>(engines) * 12);
  // Most comparisons are of numbers, not of NaN = NaN (the generator makes rules fire).
  CHECK(compared.finite > compared.values / 2);
}

// fuzzylite's chained inference (output variables in antecedents, read as the degree the rules
// before have activated the term; General activation then computes and triggers rule by rule)
// and Function terms (formulas over x, the inputs and the outputs' values), alone and together.
TEST_CASE("random chained and Function engines evaluate as in fuzzylite", "[differential][fuzzylite]") {
  fl::fuzzylite::setDecimals(17);
  const std::uint64_t seed = env_or("FUZZYNAV_DIFF_SEED", 20240611) + 1;
  const std::uint64_t engines = std::max<std::uint64_t>(1, env_or("FUZZYNAV_DIFF_ENGINES", 1000) / 2);
  Rng rng(seed);
  Compared compared;
  int chained = 0, functions = 0;
  for (std::uint64_t i = 0; i < engines; ++i) {
    fuzzynav::test::RandomEngineOptions options;
    options.chained = i % 3 != 1;
    options.functions = i % 3 != 0;
    const fz::EngineModel model = fuzzynav::test::random_engine(rng, options);
    INFO("seed " << seed << ", engine #" << i << " (chained " << options.chained << ", functions "
                 << options.functions << ")");
    for (const auto& block : model.rule_blocks)
      for (const auto& rule : block.rules)
        for (const auto& p : rule.propositions) chained += p.kind == fz::VariableKind::Output;
    for (const auto& in : model.inputs)
      for (const auto& term : in.terms) functions += std::holds_alternative<fz::Function>(term.shape);
    for (const auto& out : model.outputs)
      for (const auto& term : out.terms) functions += std::holds_alternative<fz::Function>(term.shape);
    const auto reference = fz::fuzzylite_from_model(model);
    compared += compare(model, *reference, rng, 12);
  }
  CHECK(compared.values >= static_cast<int>(engines) * 12);
  CHECK(compared.finite > compared.values / 2);
  // The generator did make what this test is about.
  CHECK(chained > static_cast<int>(engines) / 2);
  CHECK(functions > static_cast<int>(engines) / 2);
}
