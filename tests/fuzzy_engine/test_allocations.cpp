// SPDX-License-Identifier: GPL-3.0-or-later
// evaluate() allocates nothing: this executable replaces the global operator new and counts
// the allocations made while evaluating (its own executable, so the replacement disturbs no
// other test).
#include <catch2/catch.hpp>

#include "../allocation_counter.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <sstream>
#include <variant>

#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"
#include "random_model.hpp"

using fuzzynav::test::allocations_during;

namespace fz = fuzzynav::fuzzy;

TEST_CASE("the counter sees allocations (the test can fail)", "[allocations]") {
  CHECK(allocations_during([] { delete new int(3); }) == 1);
  struct alignas(64) Wide {  // over-aligned: the aligned operator new, counted too
    char bytes[64];
  };
  CHECK(allocations_during([] { delete new Wide; }) == 1);
}

TEST_CASE("evaluate allocates nothing on the paper's rulebase", "[allocations]") {
  std::ifstream in(FUZZYNAV_SOURCE_DIR "/rulebases/rodic_mester.fll");
  std::stringstream text;
  text << in.rdbuf();
  const fz::EngineModel model = fz::model_from_fuzzylite(*fz::fuzzylite_from_fll(text.str()));
  const fz::Engine engine = fz::compile(model);
  fz::Workspace workspace(engine);
  std::vector<double> inputs(engine.input_count(), 0.5), outputs(engine.output_count());
  const long count = allocations_during([&] {
    for (int i = 0; i < 1000; ++i) {
      inputs[0] = -1.5 + 3.0 * i / 1000.0;
      fz::evaluate(engine, inputs, workspace, outputs);
    }
  });
  CHECK(count == 0);
  CHECK(std::isfinite(outputs[0]));
}

TEST_CASE("evaluate allocates nothing on random engines (every operator, activation, defuzzifier)",
          "[allocations]") {
  fuzzynav::test::Rng rng(99);
  long total = 0;
  for (int e = 0; e < 400; ++e) {
    // A quarter with chained inference and Function terms (formula programs on a fixed stack).
    fuzzynav::test::RandomEngineOptions options;
    options.chained = options.functions = e % 4 == 3;
    const fz::EngineModel model = fuzzynav::test::random_engine(rng, options);
    const fz::Engine engine = fz::compile(model);
    fz::Workspace workspace(engine);
    std::vector<std::vector<double>> inputs;
    for (int k = 0; k < 20; ++k) inputs.push_back(fuzzynav::test::random_inputs(rng, model));
    std::vector<double> outputs(engine.output_count());
    total += allocations_during([&] {
      for (const auto& x : inputs) fz::evaluate(engine, x, workspace, outputs);
    });
  }
  CHECK(total == 0);
}

TEST_CASE("evaluate allocates nothing under MATLAB/Octave semantics", "[allocations][matlab]") {
  fuzzynav::test::Rng rng(7);
  long total = 0;
  int engines = 0;
  for (int e = 0; e < 600; ++e) {
    fz::EngineModel model = fuzzynav::test::random_engine(rng);
    model.semantics = fz::Semantics::Matlab;
    for (auto& block : model.rule_blocks) block.activation = fz::Activation{};
    // Keep the models .fis can express: Sugeno outputs with constant/linear terms only.
    bool expressible = true;
    for (const auto& out : model.outputs)
      if (out.defuzzifier && (out.defuzzifier->kind == fz::DefuzzifierKind::WeightedAverage ||
                              out.defuzzifier->kind == fz::DefuzzifierKind::WeightedSum))
        for (const auto& term : out.terms)
          expressible = expressible && (std::holds_alternative<fz::Constant>(term.shape) ||
                                        std::holds_alternative<fz::Linear>(term.shape));
    for (auto& block : model.rule_blocks)
      for (auto& rule : block.rules) {
        bool has_and = false, has_or = false;
        for (const auto& node : rule.antecedent) {
          has_and |= node.kind == fz::AntecedentNode::Kind::And;
          has_or |= node.kind == fz::AntecedentNode::Kind::Or;
        }
        expressible = expressible && !(has_and && has_or);
      }
    if (!expressible) continue;
    const fz::Engine engine = fz::compile(model);
    fz::Workspace workspace(engine);
    std::vector<std::vector<double>> inputs;
    for (int k = 0; k < 10; ++k) inputs.push_back(fuzzynav::test::random_inputs(rng, model));
    std::vector<double> outputs(engine.output_count());
    total += allocations_during([&] {
      for (const auto& x : inputs) fz::evaluate(engine, x, workspace, outputs);
    });
    ++engines;
  }
  CHECK(engines > 50);  // about 1 in 6 random engines is expressible in .fis
  CHECK(total == 0);
}
