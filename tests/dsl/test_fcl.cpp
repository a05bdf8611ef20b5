// SPDX-License-Identifier: GPL-3.0-or-later
// FCL (IEC 61131-7): the reader against fuzzylite's FclImporter and FclExporter, the writer
// (FLL -> FCL -> FLL keeps the model; fuzzylite's FclImporter reads what we write into an
// engine with the same outputs), and jFuzzyLogic's dialect.
#include <catch2/catch.hpp>
#include <fl/Headers.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "dsl/rulebase.hpp"
#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"
#include "model_compare.hpp"

namespace {
using namespace fuzzynav;
namespace fs = std::filesystem;

fuzzy::EngineModel load(const std::string& text, dsl::Format format, const std::string& name) {
  const dsl::LoadResult result = dsl::parse_rulebase(text, format, name);
  INFO(dsl::format(result.diagnostics));
  REQUIRE(result.model);
  return *result.model;
}

std::vector<fs::path> rulebases() {
  std::vector<fs::path> files;
  for (const char* directory : {"/rulebases", "/tests/dsl/data/valid"})
    for (const auto& entry : fs::directory_iterator(std::string(FUZZYNAV_SOURCE_DIR) + directory))
      if (entry.path().extension() == ".fll") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Our engine on `model` against fuzzylite's `engine` on 300 random inputs (within 1e-9 of the
// range width: the engines sum in other orders; NaN where the other gives NaN).
void same_outputs(const fuzzy::EngineModel& model, fl::Engine& engine) {
  const fuzzy::Engine ours = fuzzy::compile(model);
  fuzzy::Workspace workspace(ours);
  std::mt19937_64 rng(7);
  std::vector<double> inputs(model.inputs.size()), outputs(model.outputs.size());
  for (int k = 0; k < 300; ++k) {
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const double lo = model.inputs[i].minimum, hi = model.inputs[i].maximum;
      inputs[i] = lo == hi ? lo : std::uniform_real_distribution<double>(lo, hi)(rng);
      engine.getInputVariable(i)->setValue(inputs[i]);
    }
    fuzzy::evaluate(ours, inputs, workspace, outputs);
    engine.process();
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      const double theirs = engine.getOutputVariable(o)->getValue();
      const double width = model.outputs[o].maximum - model.outputs[o].minimum;
      INFO("output " << model.outputs[o].name << ": ours " << outputs[o] << ", fuzzylite " << theirs);
      if (std::isnan(theirs))
        CHECK(std::isnan(outputs[o]));
      else
        CHECK(std::fabs(outputs[o] - theirs) <= 1e-9 * (width > 0 ? width : 1.0));
    }
  }
}
// fuzzylite's FclImporter joins a formula's words without blanks ("1 and x" -> "1andx"): it
// cannot read a Function with `and`/`or` (from FCL; its FLL importer can).
bool formula_with_words(const fuzzy::EngineModel& model) {
  const auto has = [](const auto& variables) {
    for (const auto& v : variables)
      for (const auto& t : v.terms)
        if (const auto* f = std::get_if<fuzzy::Function>(&t.shape))
          if (f->formula.find(" and ") != std::string::npos || f->formula.find(" or ") != std::string::npos)
            return true;
    return false;
  };
  return has(model.inputs) || has(model.outputs);
}
}  // namespace

TEST_CASE("fcl: FLL -> FCL -> model keeps the model, and fuzzylite's FclImporter reads what we write",
          "[fcl]") {
  int files = 0;
  for (const fs::path& path : rulebases()) {
    SECTION(path.filename().string()) {
      fuzzy::EngineModel original = load(test::read_file(path.string()), dsl::Format::Fll, path.string());
      // FCL's rule blocks activate with General (fuzzylite's FclImporter sets it), which is what
      // an absent activation means.
      for (auto& block : original.rule_blocks)
        if (!block.activation) block.activation = fuzzy::Activation{};
      const dsl::WriteResult fcl = dsl::write_rulebase(original, dsl::Format::Fcl);
      INFO(dsl::format(fcl.diagnostics));
      REQUIRE(fcl.text);
      const fuzzy::EngineModel back = load(*fcl.text, dsl::Format::Fcl, "written.fcl");
      CHECK(test::model_difference(original, back, /*compare_rule_text=*/false) == "");
      // FCL -> FLL -> FCL writes the same text.
      const dsl::WriteResult fll = dsl::write_rulebase(back, dsl::Format::Fll);
      REQUIRE(fll.text);
      CHECK(dsl::write_rulebase(load(*fll.text, dsl::Format::Fll, "again.fll"), dsl::Format::Fcl).text ==
            fcl.text);
      // fuzzylite reads our FCL into an engine with our outputs, unless it carries directives
      // fuzzylite skips (a resolution, weighted type or activation it would replace).
      if (fcl.text->find("//@resolution") == std::string::npos &&
          fcl.text->find("//@weighted") == std::string::npos &&
          fcl.text->find("//@activation") == std::string::npos &&
          fcl.text->find("//@lock-range") == std::string::npos &&
          original.semantics == fuzzy::Semantics::Fuzzylite && !formula_with_words(original)) {
        std::unique_ptr<fl::Engine> engine(fl::FclImporter().fromString(*fcl.text));
        for (const fl::RuleBlock* block : engine->ruleBlocks())
          for (const fl::Rule* rule : block->rules()) CHECK(rule->isLoaded());
        same_outputs(original, *engine);
      }
    }
    ++files;
  }
  CHECK(files >= 8);
}

TEST_CASE("fcl: what fuzzylite's FclExporter writes reads into the model fuzzylite has", "[fcl]") {
  for (const fs::path& path : rulebases()) {
    SECTION(path.filename().string()) {
      const fuzzy::EngineModel original =
          load(test::read_file(path.string()), dsl::Format::Fll, path.string());
      if (original.semantics != fuzzy::Semantics::Fuzzylite || formula_with_words(original)) continue;
      const auto reference = fuzzy::fuzzylite_from_model(original);
      fl::fuzzylite::setDecimals(17);  // the exporter's 3 decimals would change the terms
      const std::string text = fl::FclExporter().toString(reference.get());
      fl::fuzzylite::setDecimals(3);
      const fuzzy::EngineModel ours = load(text, dsl::Format::Fcl, "exported.fcl");
      // fuzzylite's FCL keeps no resolution, weighted type, activation or input lock-range;
      // compare outputs with the engine fuzzylite's FclImporter makes of the same text.
      std::unique_ptr<fl::Engine> imported(fl::FclImporter().fromString(text));
      same_outputs(ours, *imported);
    }
  }
}

TEST_CASE("fcl: jFuzzyLogic's dialect maps onto fuzzylite's model", "[fcl]") {
  const std::string path = std::string(FUZZYNAV_SOURCE_DIR) + "/tests/dsl/data/fcl/jfuzzylogic_dialect.fcl";
  const dsl::LoadResult loaded = dsl::load_rulebase(path);
  INFO(dsl::format(loaded.diagnostics));
  REQUIRE(loaded.model);
  const fuzzy::EngineModel& m = *loaded.model;
  // service has no RANGE: taken from its terms' extent (0 .. 10), with a warning.
  CHECK(m.inputs[0].minimum == 0.0);
  CHECK(m.inputs[0].maximum == 10.0);
  CHECK(m.inputs[1].minimum == 0.0);  // the RANGE in VAR_INPUT
  CHECK(m.inputs[1].maximum == 10.0);
  CHECK(std::get<fuzzy::Triangle>(m.inputs[0].terms[1].shape).vertex_b == 5.0);
  const auto& bell = std::get<fuzzy::Bell>(m.inputs[1].terms[1].shape);  // GBELL a b mean
  CHECK(bell.center == 10.0);
  CHECK(bell.width == 2.0);
  CHECK(bell.slope == 3.0);
  CHECK(std::holds_alternative<fuzzy::Constant>(m.outputs[1].terms[0].shape));
  CHECK(m.outputs[1].lock_previous);                             // DEFAULT := NC
  CHECK(m.outputs[0].aggregation == fuzzy::SNorm::Maximum);      // ACCU of the rule block
  CHECK(m.rule_blocks[0].disjunction == fuzzy::SNorm::Maximum);  // the dual of AND : MIN
  const auto& rules = m.rule_blocks[0].rules;
  REQUIRE(rules.size() == 4);
  CHECK(rules[0].consequents.size() == 2);  // `, mood IS sad`
  CHECK(rules[2].propositions[1].hedges ==
        std::vector<fuzzy::Hedge>{fuzzy::Hedge::Not});  // NOT food IS rancid
  CHECK(rules[2].weight == 0.8);
  CHECK(rules[3].propositions[0].hedges == std::vector<fuzzy::Hedge>{fuzzy::Hedge::Very});
  // And it evaluates: fuzzylite on the same model agrees.
  const auto reference = fuzzy::fuzzylite_from_model(m);
  same_outputs(m, *reference);
}
