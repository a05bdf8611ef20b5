// SPDX-License-Identifier: GPL-3.0-or-later
// The data objective of `fuzzynav tune --data DATA.csv` (docs/tuning.md): a CSV file whose
// header names the rulebase's inputs and some of its outputs (the targets), one sample per row,
// and the cost of a candidate rulebase on it.
//
// Cost: the RMSE of the outputs normalised by each output's range width, over every target cell
// of every row (one pooled RMSE; per-output RMSEs are reported too). An empty or `nan` target
// cell is skipped; a row where the rulebase gives NaN and the target does not counts as an error
// of one full range width. Rows are independent samples: each is evaluated from a fresh engine
// state (lock-previous does not carry over).
//
// Evaluation: the candidate is compiled once (fuzzy::compile) and the rows are cut into chunks
// of kChunkRows, evaluated on the pool's threads with one fuzzy::Workspace per thread; each
// chunk's sums are kept apart and added in chunk order, so the cost is the same bits at any
// --jobs. Nothing is allocated per row.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/csv.hpp"
#include "common/diagnostic.hpp"
#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/model.hpp"
#include "tune/pool.hpp"

namespace fuzzynav::tune {

inline constexpr std::size_t kMaxDataFileBytes = common::kMaxCsvFileBytes;  // 64 MiB, as eval --csv
inline constexpr std::size_t kChunkRows = 256;

struct DataSet {
  std::string file;
  std::size_t rows = 0;
  std::size_t input_count = 0;
  std::vector<double> inputs;              // rows x input_count, the model's input order
  std::vector<std::size_t> target_output;  // the output index of each target column
  std::vector<double> targets;             // rows x target_output.size(); NaN: no target
  std::size_t target_cells = 0;            // finite targets
};

struct DataLoad {
  std::optional<DataSet> data;
  std::vector<common::Diagnostic> diagnostics;  // errors (then no data) and warnings
};

// Reads DATA.csv against the model's variables. Errors, each FILE:LINE:COL with the line: no
// header, a column named twice, an input without a column, no output column ("no target
// column"), a row with too few or too many cells, a cell that is not a number, an input that is
// not finite, an infinite target, no finite target at all. A column that is neither an input nor
// an output is a warning (ignored). The CSV dialect is common/csv.hpp's (quoted cells, a BOM,
// CRLF, blank lines skipped), as eval --csv reads it.
DataLoad load_data(const std::filesystem::path& file, const fuzzy::EngineModel& model);
DataLoad parse_data(std::string_view text, const std::string& file_name, const fuzzy::EngineModel& model);

struct DataCost {
  double rmse = 0.0;                // pooled over every target cell, each normalised
  std::vector<double> output_rmse;  // per target column (NaN where it has no finite target)
};

// The cost of `engine` (compiled from a model with the variables `data` was read for).
class DataObjective {
 public:
  explicit DataObjective(const DataSet& data, const fuzzy::EngineModel& model);
  const DataSet& data() const { return *data_; }
  // The names of the per-output costs: "rmse.<output>" per target column.
  const std::vector<std::string>& output_names() const { return output_names_; }

  // One candidate, its rows on the pool.
  DataCost evaluate(const fuzzy::Engine& engine, Pool& pool) const;
  // Several candidates at once (chunks of every candidate on the pool).
  std::vector<DataCost> evaluate(std::span<const fuzzy::Engine* const> engines, Pool& pool) const;

 private:
  const DataSet* data_;
  std::vector<double> inverse_width_;  // per target column
  std::vector<std::string> output_names_;
  std::size_t chunks_ = 0;
};

}  // namespace fuzzynav::tune
