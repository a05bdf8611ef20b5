// SPDX-License-Identifier: GPL-3.0-or-later
#include "common.hpp"

#include <unistd.h>

#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "dsl/rulebase.hpp"
#include "fuzzy_engine/engine.hpp"

namespace fuzzynav::test {

std::string source_path(const std::string& relative) {
  return (std::filesystem::path(FUZZYNAV_SOURCE_DIR) / relative).string();
}

fuzzy::EngineModel load_model(const std::string& relative) {
  const dsl::LoadResult loaded = dsl::load_rulebase(source_path(relative));
  if (!loaded.model)
    throw std::runtime_error("cannot load " + relative + ": " + dsl::format(loaded.diagnostics));
  return *loaded.model;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path scratch_directory(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("fuzzynav_test_tune_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

tune::DataSet make_data(const fuzzy::EngineModel& truth, std::size_t rows, std::uint64_t seed) {
  tune::DataSet data;
  data.file = "made.csv";
  data.rows = rows;
  data.input_count = truth.inputs.size();
  for (std::size_t o = 0; o < truth.outputs.size(); ++o) data.target_output.push_back(o);
  std::mt19937_64 random(seed);
  const fuzzy::Engine engine = fuzzy::compile(truth);
  fuzzy::Workspace workspace(engine);
  std::vector<double> inputs(truth.inputs.size()), outputs(truth.outputs.size());
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t i = 0; i < inputs.size(); ++i)
      inputs[i] =
          std::uniform_real_distribution<double>(truth.inputs[i].minimum, truth.inputs[i].maximum)(random);
    workspace.reset();
    fuzzy::evaluate(engine, inputs, workspace, outputs);
    data.inputs.insert(data.inputs.end(), inputs.begin(), inputs.end());
    data.targets.insert(data.targets.end(), outputs.begin(), outputs.end());
    data.target_cells += outputs.size();
  }
  return data;
}

}  // namespace fuzzynav::test
