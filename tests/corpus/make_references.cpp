// Makes the reference outputs of the FLL and FCL files of the corpus with fuzzylite 6 (the tool
// that owns these formats): each file is read by fuzzylite's own FllImporter or FclImporter and
// evaluated on the corpus's input rows, in sequence. Files fuzzylite's FclImporter cannot read
// (jFuzzyLogic's: uppercase rule keywords, TRIAN, ...) are evaluated by fuzzylite on the model
// fuzzynav's reader makes of them; the CSV says which on its first line.
// .fis references are Octave's (generate_fis.m). Usage: corpus_references CORPUS_DIR
#include <fl/Headers.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "corpus.hpp"
#include "dsl/rulebase.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"

namespace corpus = fuzzynav::corpus;
namespace dsl = fuzzynav::dsl;
namespace fuzzy = fuzzynav::fuzzy;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: corpus_references CORPUS_DIR\n";
    return 2;
  }
  int failures = 0;
  for (const auto& path : corpus::rulebase_files(argv[1])) {
    if (path.extension() == ".fis") continue;
    const dsl::LoadResult loaded = dsl::load_rulebase(path);
    if (!loaded.model) {
      std::cerr << dsl::format(loaded.diagnostics) << path << ": not loaded, no reference\n";
      ++failures;
      continue;
    }
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    fuzzy::FuzzyliteEngine engine;
    std::string how;
    try {
      if (path.extension() == ".fll") {
        engine = fuzzy::fuzzylite_from_fll(text.str(), path.string());
        how = "fuzzylite 6 FllImporter";
      } else {
        std::unique_ptr<fl::Engine> imported;
        try {
          imported.reset(fl::FclImporter().fromString(text.str()));
          bool loaded_rules = true;
          for (const fl::RuleBlock* block : imported->ruleBlocks())
            for (const fl::Rule* rule : block->rules()) loaded_rules = loaded_rules && rule->isLoaded();
          if (!loaded_rules) imported.reset();
        } catch (const std::exception&) {
          imported.reset();
        }
        if (imported) {
          engine.reset(imported.release());
          how = "fuzzylite 6 FclImporter";
        } else {
          engine = fuzzy::fuzzylite_from_model(*loaded.model);
          how = "fuzzylite 6 on fuzzynav's reading (fuzzylite's FclImporter cannot read this file)";
        }
      }
    } catch (const std::exception& e) {
      std::cerr << path << ": " << e.what() << "\n";
      ++failures;
      continue;
    }
    corpus::Table table;
    for (std::size_t i = 0; i < engine->numberOfInputVariables(); ++i)
      table.header.push_back(engine->getInputVariable(i)->getName());
    for (std::size_t i = 0; i < engine->numberOfOutputVariables(); ++i)
      table.header.push_back(engine->getOutputVariable(i)->getName());
    for (const auto& row : corpus::input_rows(*loaded.model, 60)) {
      for (std::size_t i = 0; i < row.size(); ++i) engine->getInputVariable(i)->setValue(row[i]);
      engine->process();
      std::vector<double> values = row;
      for (std::size_t i = 0; i < engine->numberOfOutputVariables(); ++i)
        values.push_back(engine->getOutputVariable(i)->getValue());
      table.rows.push_back(std::move(values));
    }
    corpus::write_csv(corpus::reference_of(path), table);
    // The first line says what made it (read_csv skips # lines).
    std::ifstream written(corpus::reference_of(path));
    std::stringstream body;
    body << written.rdbuf();
    std::ofstream(corpus::reference_of(path)) << "# made by " << how << "\n" << body.str();
    std::cout << path.string() << ": " << how << ", " << table.rows.size() << " rows\n";
  }
  return failures == 0 ? 0 : 1;
}
