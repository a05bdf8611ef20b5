// SPDX-License-Identifier: GPL-3.0-or-later
#include "tune/data.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "common/csv.hpp"

namespace fuzzynav::tune {

namespace {

// A number: decimal or exponent notation, an optional '+', "nan"/"inf" in any case.
std::optional<double> number(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    if (error == std::errc::result_out_of_range && end == text.data() + text.size())
      return text.front() == '-' ? -std::numeric_limits<double>::infinity()
                                 : std::numeric_limits<double>::infinity();
    return std::nullopt;
  }
  return value;
}

DataLoad read(const common::CsvFile& csv, const fuzzy::EngineModel& model) {
  DataLoad load;
  if (!csv.ok()) return {std::nullopt, {*csv.error}};
  const auto error = [&](const common::CsvRow& row, int column, std::string message) {
    load.diagnostics.push_back(common::csv_diagnostic(csv, row, column, std::move(message)));
    load.data.reset();
    return std::move(load);
  };
  if (csv.rows.empty()) {
    load.diagnostics.push_back(common::diagnostic_at(
        csv.text, csv.file, 0,
        "empty file: expected a header row naming the inputs and target outputs, then rows"));
    return load;
  }
  DataSet data;
  data.file = csv.file;
  data.input_count = model.inputs.size();
  std::vector<long> column_input, column_target;  // per column: input index or -1; target index or -1

  // The header: the inputs (all of them) and the targets (some outputs), in any order.
  const common::CsvRow& header = csv.rows.front();
  std::vector<bool> input_seen(model.inputs.size(), false), output_seen(model.outputs.size(), false);
  std::vector<std::string> names;
  for (const auto& v : model.inputs) names.push_back(v.name);
  for (const auto& v : model.outputs) names.push_back(v.name);
  for (const common::CsvCell& cell : header.cells) {
    if (number(cell.text) && !cell.text.empty())
      return error(
          header, cell.column,
          "expected a header row naming the columns (the rulebase's inputs and target outputs), found "
          "the number '" +
              cell.text + "'");
    long input = -1, output = -1;
    for (std::size_t i = 0; i < model.inputs.size(); ++i)
      if (model.inputs[i].name == cell.text) input = static_cast<long>(i);
    for (std::size_t o = 0; o < model.outputs.size(); ++o)
      if (model.outputs[o].name == cell.text) output = static_cast<long>(o);
    if (input >= 0 && input_seen[static_cast<std::size_t>(input)])
      return error(header, cell.column, "input '" + cell.text + "' has two columns");
    if (output >= 0 && output_seen[static_cast<std::size_t>(output)])
      return error(header, cell.column, "output '" + cell.text + "' has two columns");
    if (input >= 0) input_seen[static_cast<std::size_t>(input)] = true;
    if (output >= 0) output_seen[static_cast<std::size_t>(output)] = true;
    column_input.push_back(input);
    column_target.push_back(output >= 0 ? static_cast<long>(data.target_output.size()) : -1);
    if (output >= 0) data.target_output.push_back(static_cast<std::size_t>(output));
    if (input < 0 && output < 0) {
      const std::string suggestion = common::closest_name(cell.text, names);
      common::Diagnostic d = common::csv_diagnostic(
          csv, header, cell.column,
          "column '" + cell.text + "' is neither an input nor an output of the rulebase" +
              (suggestion.empty() ? "" : " (did you mean '" + suggestion + "'?)") + "; it is ignored");
      d.severity = common::Severity::Warning;
      load.diagnostics.push_back(std::move(d));
    }
  }
  std::string missing;
  for (std::size_t i = 0; i < model.inputs.size(); ++i)
    if (!input_seen[i]) missing += (missing.empty() ? "'" : ", '") + model.inputs[i].name + "'";
  if (!missing.empty())
    return error(header, 1,
                 "the header has no column for the input" +
                     std::string(missing.find(',') == std::string::npos ? " " : "s ") + missing +
                     ": add a column for each (every input needs a value in every row)");
  if (data.target_output.empty()) {
    std::string outputs;
    for (const auto& o : model.outputs) outputs += (outputs.empty() ? "" : ", ") + o.name;
    return error(header, 1,
                 "no target column: the header names none of the rulebase's outputs (" + outputs +
                     "); add a column of target values for at least one");
  }

  // The rows: one sample each.
  for (std::size_t k = 1; k < csv.rows.size(); ++k) {
    const common::CsvRow& row = csv.rows[k];
    if (row.cells.size() != column_input.size()) {
      const int column = row.cells.size() > column_input.size() ? row.cells[column_input.size()].column
                                                                : static_cast<int>(row.length + 1);
      return error(row, column,
                   "expected " + std::to_string(column_input.size()) + " values (as the header), found " +
                       std::to_string(row.cells.size()));
    }
    const std::size_t r = data.rows++;
    data.inputs.resize(data.rows * data.input_count, 0.0);
    data.targets.resize(data.rows * data.target_output.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t c = 0; c < row.cells.size(); ++c) {
      const common::CsvCell& cell = row.cells[c];
      if (column_input[c] < 0 && column_target[c] < 0) continue;
      const bool target = column_target[c] >= 0;
      const std::optional<double> value =
          cell.text.empty() && target ? std::optional(std::nan("")) : number(cell.text);
      const std::string& name =
          target ? model.outputs[data.target_output[static_cast<std::size_t>(column_target[c])]].name
                 : model.inputs[static_cast<std::size_t>(column_input[c])].name;
      if (!value)
        return error(
            row, cell.column,
            "'" + cell.text + "' is not a number (" + (target ? "target" : "input") + " '" + name + "')");
      if (!target) {
        if (!std::isfinite(*value))
          return error(row, cell.column, "input values must be finite, found '" + cell.text + "'");
        data.inputs[r * data.input_count + static_cast<std::size_t>(column_input[c])] = *value;
      } else {
        if (std::isinf(*value))
          return error(
              row, cell.column,
              "a target must be a finite number, or empty / nan for none; found '" + cell.text + "'");
        data.targets[r * data.target_output.size() + static_cast<std::size_t>(column_target[c])] = *value;
        data.target_cells += std::isfinite(*value) ? 1 : 0;
      }
    }
  }
  if (data.target_cells == 0)
    return error(
        header, 1,
        "no target value: every target cell is empty or nan (" + std::to_string(data.rows) + " rows)");
  load.data = std::move(data);
  return load;
}

}  // namespace

DataLoad load_data(const std::filesystem::path& file, const fuzzy::EngineModel& model) {
  return read(common::read_csv_file(file, kMaxDataFileBytes, "data file"), model);
}

DataLoad parse_data(std::string_view text, const std::string& file_name, const fuzzy::EngineModel& model) {
  return read(common::parse_csv(std::string(text), file_name), model);
}

// ---------------------------------------------------------------------------------------------

DataObjective::DataObjective(const DataSet& data, const fuzzy::EngineModel& model) : data_(&data) {
  for (std::size_t o : data.target_output) {
    const double width = model.outputs[o].maximum - model.outputs[o].minimum;
    inverse_width_.push_back(std::isfinite(width) && width > 0 ? 1.0 / width : 1.0);
    output_names_.push_back("rmse." + model.outputs[o].name);
  }
  chunks_ = (data.rows + kChunkRows - 1) / kChunkRows;
}

DataCost DataObjective::evaluate(const fuzzy::Engine& engine, Pool& pool) const {
  const fuzzy::Engine* one[] = {&engine};
  return evaluate(one, pool).front();
}

std::vector<DataCost> DataObjective::evaluate(std::span<const fuzzy::Engine* const> engines,
                                              Pool& pool) const {
  const DataSet& d = *data_;
  const std::size_t targets = d.target_output.size();
  const std::size_t outputs = engines.empty() ? 0 : engines.front()->output_count();
  // Per (candidate, chunk, target): sum of squared normalised errors and the count.
  std::vector<double> sums(engines.size() * chunks_ * targets, 0.0);
  std::vector<std::size_t> counts(engines.size() * chunks_ * targets, 0);
  struct Scratch {
    std::optional<fuzzy::Workspace> workspace;
    std::vector<double> outputs;
  };
  std::vector<Scratch> scratch(pool.threads());
  for (Scratch& s : scratch) s.outputs.assign(outputs, 0.0);
  pool.for_each(engines.size() * chunks_, [&](std::size_t task, unsigned worker) {
    const std::size_t c = task / chunks_, k = task % chunks_;
    const fuzzy::Engine& engine = *engines[c];
    Scratch& s = scratch[worker];
    if (!s.workspace || !s.workspace->belongs_to(engine)) s.workspace.emplace(engine);
    double* sum = &sums[task * targets];
    std::size_t* count = &counts[task * targets];
    const std::size_t end = std::min(d.rows, (k + 1) * kChunkRows);
    for (std::size_t r = k * kChunkRows; r < end; ++r) {
      s.workspace->reset();
      fuzzy::evaluate(engine, std::span(&d.inputs[r * d.input_count], d.input_count), *s.workspace,
                      s.outputs);
      const double* target = &d.targets[r * targets];
      for (std::size_t j = 0; j < targets; ++j) {
        if (std::isnan(target[j])) continue;
        const double y = s.outputs[d.target_output[j]];
        const double e = std::isfinite(y) ? (y - target[j]) * inverse_width_[j] : 1.0;
        sum[j] += e * e;
        ++count[j];
      }
    }
  });
  std::vector<DataCost> costs(engines.size());
  for (std::size_t c = 0; c < engines.size(); ++c) {
    double total = 0.0;
    std::size_t cells = 0;
    costs[c].output_rmse.assign(targets, 0.0);
    for (std::size_t j = 0; j < targets; ++j) {
      double sum = 0.0;
      std::size_t count = 0;
      for (std::size_t k = 0; k < chunks_; ++k) {  // in chunk order: the same bits at any --jobs
        sum += sums[(c * chunks_ + k) * targets + j];
        count += counts[(c * chunks_ + k) * targets + j];
      }
      costs[c].output_rmse[j] = count ? std::sqrt(sum / static_cast<double>(count)) : std::nan("");
      total += sum;
      cells += count;
    }
    costs[c].rmse = cells ? std::sqrt(total / static_cast<double>(cells)) : std::nan("");
  }
  return costs;
}

}  // namespace fuzzynav::tune
