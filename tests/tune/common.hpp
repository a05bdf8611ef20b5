// SPDX-License-Identifier: GPL-3.0-or-later
// Shared helpers of the tune tests: the shipped rulebases, scratch directories, data sets made
// by a rulebase.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzzy_engine/model.hpp"
#include "tune/data.hpp"

namespace fuzzynav::test {

std::string source_path(const std::string& relative);  // FUZZYNAV_SOURCE_DIR / relative
fuzzy::EngineModel load_model(const std::string& relative);
std::string read_text(const std::filesystem::path& file);

// An empty directory for one test (removed first if there), under the system's temp folder.
std::filesystem::path scratch_directory(const std::string& name);

// A data set: `rows` uniform random inputs over each input's range (seeded), and every output
// of `truth` at them as the targets.
tune::DataSet make_data(const fuzzy::EngineModel& truth, std::size_t rows, std::uint64_t seed);

}  // namespace fuzzynav::test
