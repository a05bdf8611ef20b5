// What the corpus test and its reference generator share: the files, the input rows, the CSV
// format of the references (header: the input names, then the output names; one row per
// evaluation, in sequence; numbers with 17 digits, `nan`).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::corpus {

// Every rulebase file under `root` (fll/, fcl/, fis/), sorted.
std::vector<std::filesystem::path> rulebase_files(const std::filesystem::path& root);

// NAME.fll -> NAME.reference.csv next to it.
std::filesystem::path reference_of(const std::filesystem::path& rulebase);

// The input rows for a model: its ranges' ends and middle, then `count` uniform points (seed
// fixed), every input inside its range (Octave's evalfis refuses others).
std::vector<std::vector<double>> input_rows(const fuzzy::EngineModel& model, std::size_t count);

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};
Table read_csv(const std::filesystem::path& path);
void write_csv(const std::filesystem::path& path, const Table& table);

}  // namespace fuzzynav::corpus
