// SPDX-License-Identifier: GPL-3.0-or-later
// Inputs and outputs by name (fuzzy_engine/variables.hpp) against the positional API.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/variables.hpp"

namespace fz = fuzzynav::fuzzy;

namespace {

// Two inputs and two outputs, declared in an order that differs from the alphabetical one, so
// that a by-name path that sorted names would put values in the wrong slots.
fz::EngineModel model() {
  fz::EngineModel m;
  m.name = "named";
  for (const char* name : {"zeta", "alpha"}) {
    fz::InputVariable in;
    in.name = name;
    in.minimum = 0.0;
    in.maximum = 1.0;
    in.terms.push_back({"HIGH", fz::Ramp{0.0, 1.0}});
    m.inputs.push_back(in);
  }
  for (const char* name : {"y", "b"}) {
    fz::OutputVariable out;
    out.name = name;
    out.minimum = 0.0;
    out.maximum = 1.0;
    out.defuzzifier = fz::Defuzzifier{fz::DefuzzifierKind::WeightedAverage, 100, fz::WeightedType::Automatic};
    out.terms.push_back({"ONE", fz::Constant{1.0}});
    out.terms.push_back({"ZERO", fz::Constant{0.0}});
    out.default_value = 0.5;
    m.outputs.push_back(out);
  }
  // y follows zeta, b follows alpha: if zeta is HIGH then y is ONE; if zeta is not HIGH then y is ZERO ...
  fz::RuleBlock block;
  block.conjunction = fz::TNorm::Minimum;
  block.implication = fz::TNorm::Minimum;
  for (int input = 0; input < 2; ++input)
    for (int high = 0; high < 2; ++high) {
      fz::Rule rule;
      rule.propositions.push_back(
          {input, 0, high ? std::vector<fz::Hedge>{} : std::vector<fz::Hedge>{fz::Hedge::Not}});
      rule.antecedent.push_back({fz::AntecedentNode::Kind::Proposition, 0});
      rule.consequents.push_back({input, high ? 0 : 1, {}});
      block.rules.push_back(rule);
    }
  m.rule_blocks.push_back(block);
  return m;
}

}  // namespace

TEST_CASE("by name: indices follow the model's order", "[variables]") {
  const fz::Engine engine = fz::compile(model());
  CHECK(fz::input_index(engine, "zeta") == 0);
  CHECK(fz::input_index(engine, "alpha") == 1);
  CHECK(fz::output_index(engine, "y") == 0);
  CHECK(fz::output_index(engine, "b") == 1);
  CHECK(fz::find_input(engine.model(), "y") == std::nullopt);   // an output, not an input
  CHECK(fz::find_output(engine.model(), "Y") == std::nullopt);  // case-sensitive
}

TEST_CASE("by name: unknown names are errors that list the valid ones", "[variables]") {
  const fz::Engine engine = fz::compile(model());
  CHECK_THROWS_WITH(fz::input_index(engine, "alpah"),
                    "'alpah' is not an input of 'named'; its inputs are: zeta, alpha");
  CHECK_THROWS_WITH(fz::output_index(engine, "zeta"),
                    "'zeta' is not an output of 'named'; its outputs are: y, b");
  CHECK_THROWS_WITH(fz::input_vector(engine, {{"zeta", 0.5}}),
                    "no value for 'alpha' (the inputs of 'named': zeta, alpha)");
  CHECK_THROWS_WITH(fz::input_vector(engine, {{"zeta", 0.5}, {"alpha", 0.5}, {"beta", 1.0}}),
                    "'beta' is not an input (the inputs of 'named': zeta, alpha)");
  CHECK_THROWS_AS(fz::input_vector(engine, {{"a", 0.5}, {"b", 0.5}}), fz::UnknownVariable);
}

TEST_CASE("by name: evaluate gives what the positional evaluate gives", "[variables]") {
  const fz::Engine engine = fz::compile(model());
  fz::Workspace named_workspace(engine), workspace(engine);
  for (double zeta : {0.0, 0.2, 0.9, 1.0})
    for (double alpha : {0.1, 0.6}) {
      const fz::NamedValues out = fz::evaluate(engine, {{"alpha", alpha}, {"zeta", zeta}}, named_workspace);
      const std::vector<double> in{zeta, alpha};
      std::vector<double> positional(2);
      fz::evaluate(engine, in, workspace, positional);
      REQUIRE(out.size() == 2);
      CHECK(out.at("y") == positional[0]);
      CHECK(out.at("b") == positional[1]);
      // y follows zeta and b follows alpha (Ramp 0..1, ONE/ZERO weighted by HIGH / not HIGH).
      CHECK(out.at("y") == Approx(zeta).margin(1e-12));
      CHECK(out.at("b") == Approx(alpha).margin(1e-12));
    }
  CHECK(fz::input_vector(engine, {{"alpha", 2.0}, {"zeta", 3.0}}) == std::vector<double>{3.0, 2.0});
}
