// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav eval: evaluate a rulebase at given inputs (or at every row of a CSV file), print its
// outputs, and with --trace show how it got there (a text rule viewer).
//
//   fuzzynav eval RULEBASE name=value ... [--trace] [--json] [--engine native|fuzzylite]
//   fuzzynav eval RULEBASE --csv IN.csv [name=value ...]
//
// Every input needs a value: a missing one is an error that lists the missing names (no
// silent default). With --csv, columns come from the header row if there is one (then
// name=value arguments may supply inputs the file lacks), otherwise in the rulebase's input
// order; rows are evaluated in order with one engine state, as a time series (lock-previous
// carries over from row to row).
#include <CLI/App.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "apps/rulebase_loader.hpp"
#include "experiment/trace_text.hpp"
#include "common/csv.hpp"
#include "dsl/diagnostic.hpp"
#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"

namespace fuzzynav::app {
namespace {

struct EvalOptions {
  std::string rulebase;
  std::vector<std::string> assignments;
  bool trace = false;
  bool json = false;
  std::string csv;
  std::string backend = "native";
};

// A failure the user can fix (exit status 1); the message is complete (it names the input,
// or is a formatted FILE:LINE:COL diagnostic).
struct InputError {
  std::string message;
};

// CSV cells: full precision, %.17g.
std::string full_precision(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return std::string(s);
}

std::vector<std::string> input_names(const fuzzy::EngineModel& model) {
  std::vector<std::string> names;
  for (const auto& in : model.inputs) names.push_back(in.name);
  return names;
}

std::optional<std::size_t> input_index(const fuzzy::EngineModel& model, std::string_view name) {
  for (std::size_t i = 0; i < model.inputs.size(); ++i)
    if (model.inputs[i].name == name) return i;
  return std::nullopt;
}

std::string unknown_input_message(const fuzzy::EngineModel& model, const std::string& name) {
  std::string message = "unknown input '" + name + "'";
  const std::string suggestion = dsl::closest_name(name, input_names(model));
  if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
  std::string known;
  for (const auto& in : model.inputs) known += (known.empty() ? "" : ", ") + in.name;
  return message + " (inputs: " + known + ")";
}

// What name=value arguments get wrong by themselves, before the rulebase is read: usage errors
// (exit 2). A name the rulebase does not have is invalid input (exit 1), in parse_assignments.
void check_assignment_syntax(const std::vector<std::string>& assignments) {
  std::vector<std::string> names;
  for (const std::string& assignment : assignments) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos) throw UsageError{"expected name=value, got '" + assignment + "'"};
    const std::string name = trim(std::string_view(assignment).substr(0, eq));
    const std::string text = trim(std::string_view(assignment).substr(eq + 1));
    if (name.empty()) throw UsageError{"expected name=value, got '" + assignment + "' (no input name)"};
    if (!parse_number(text)) throw UsageError{"input '" + name + "': '" + text + "' is not a number"};
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw UsageError{"input '" + name + "' is given twice"};
    names.push_back(name);
  }
}

// name=value arguments, as values by input index (unset: std::nullopt).
std::vector<std::optional<double>> parse_assignments(const fuzzy::EngineModel& model,
                                                     const std::vector<std::string>& assignments) {
  std::vector<std::optional<double>> values(model.inputs.size());
  for (const std::string& assignment : assignments) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos) throw InputError{"expected name=value, got '" + assignment + "'"};
    const std::string name = trim(std::string_view(assignment).substr(0, eq));
    const std::string text = trim(std::string_view(assignment).substr(eq + 1));
    const auto index = input_index(model, name);
    if (!index) throw InputError{unknown_input_message(model, name)};
    const auto value = parse_number(text);
    if (!value) throw InputError{"input '" + name + "': '" + text + "' is not a number"};
    if (values[*index]) throw InputError{"input '" + name + "' is given twice"};
    values[*index] = *value;
  }
  return values;
}

// `hint`: how to give the missing values where the user is (name=value arguments, CSV columns).
std::string missing_inputs_message(const fuzzy::EngineModel& model, const std::vector<bool>& have,
                                   const std::string& hint = "give name=value for every input") {
  std::string missing;
  std::size_t count = 0;
  for (std::size_t i = 0; i < model.inputs.size(); ++i)
    if (!have[i]) {
      missing += (missing.empty() ? "" : ", ") + model.inputs[i].name;
      ++count;
    }
  return std::string(count == 1 ? "missing a value for input " : "missing values for inputs ") + missing +
         " (" + hint + ")";
}

// ---- one evaluation, printed ------------------------------------------------------------------

void print_text(const fuzzy::EngineModel& model, const std::vector<double>& outputs,
                const fuzzy::Trace* trace) {
  std::cout << experiment::evaluation_text(model, outputs, trace);
}

nlohmann::ordered_json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

void print_json(const fuzzy::EngineModel& model, const std::vector<double>& outputs,
                const fuzzy::Trace* trace) {
  nlohmann::ordered_json doc;
  nlohmann::ordered_json values = nlohmann::ordered_json::object();
  for (std::size_t o = 0; o < model.outputs.size(); ++o)
    values[model.outputs[o].name] = number_or_null(outputs[o]);
  doc["outputs"] = values;
  if (trace) {
    nlohmann::ordered_json inputs = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < model.inputs.size(); ++i) {
      nlohmann::ordered_json terms = nlohmann::ordered_json::object();
      for (std::size_t t = 0; t < model.inputs[i].terms.size(); ++t)
        terms[model.inputs[i].terms[t].name] = number_or_null(trace->input_degrees[i][t]);
      inputs[model.inputs[i].name] = {{"value", number_or_null(trace->inputs[i])}, {"terms", terms}};
    }
    doc["inputs"] = inputs;
    nlohmann::ordered_json rules = nlohmann::ordered_json::array();
    for (const fuzzy::RuleTrace& r : trace->rules) {
      const fuzzy::RuleBlock& block = model.rule_blocks[r.block];
      rules.push_back({{"block", block.name},
                       {"index", r.rule + 1},
                       {"rule", experiment::rule_text(model, block.rules[r.rule])},
                       {"activation", number_or_null(r.activation_degree)},
                       {"fired", r.fired}});
    }
    doc["rules"] = rules;
    nlohmann::ordered_json fuzzy_outputs = nlohmann::ordered_json::object();
    for (std::size_t o = 0; o < model.outputs.size(); ++o) {
      const fuzzy::OutputTrace& ot = trace->outputs[o];
      nlohmann::ordered_json activated = nlohmann::ordered_json::array();
      for (const auto& a : ot.activated)
        activated.push_back(
            {{"term", model.outputs[o].terms[a.term].name}, {"degree", number_or_null(a.degree)}});
      nlohmann::ordered_json entry = {{"defuzzified", ot.defuzzified}, {"activated", activated}};
      if (!ot.x.empty()) {
        nlohmann::ordered_json membership = nlohmann::ordered_json::array();
        for (double m : ot.membership) membership.push_back(number_or_null(m));
        entry["aggregated"] = {{"x", ot.x}, {"membership", membership}};
      }
      fuzzy_outputs[model.outputs[o].name] = entry;
    }
    doc["fuzzy_outputs"] = fuzzy_outputs;
  }
  std::cout << doc.dump(2) << "\n";
}

// ---- CSV ---------------------------------------------------------------------------------------

[[noreturn]] void csv_error(const common::CsvFile& csv, const common::CsvRow& row, int column,
                            std::string message) {
  std::string text = dsl::format(common::csv_diagnostic(csv, row, column, std::move(message)));
  if (!text.empty() && text.back() == '\n') text.pop_back();
  throw InputError{text};
}

int run_csv(const LoadedRulebase& rulebase, const EvalOptions& options) {
  const fuzzy::EngineModel& model = *rulebase.model;
  const std::vector<std::optional<double>> fixed_values = parse_assignments(model, options.assignments);
  // Read through the bounded reader (common/csv.hpp): a pipe, a device or a file over the
  // limit is refused while reading; all rows are held in memory.
  const common::CsvFile csv = common::read_csv_file(options.csv);
  if (!csv.ok()) {
    std::string text = dsl::format(*csv.error);
    if (!text.empty() && text.back() == '\n') text.pop_back();
    throw InputError{text};
  }
  if (csv.rows.empty())
    throw InputError{
        options.csv + ": error: " + (csv.text.empty() ? "empty file" : "file has only blank lines") +
        ": expected CSV rows (an optional header row naming the inputs, then one row per evaluation)"};
  auto evaluator =
      fuzzy::make_evaluator(options.backend, model, rulebase.format == "fll" ? rulebase.text : "");

  // column -> input index; inputs not in the columns come from name=value.
  std::vector<std::size_t> column_input;
  bool mapped = false;
  std::vector<double> inputs(model.inputs.size());
  std::vector<double> rows;  // the rows' inputs, one row after the other
  std::size_t evaluated_rows = 0;
  std::string result;
  for (std::size_t o = 0; o < model.outputs.size(); ++o) result += (o ? "," : "") + model.outputs[o].name;
  result += "\n";
  for (const common::CsvRow& row : csv.rows) {
    const std::vector<common::CsvCell>& cells = row.cells;
    if (!mapped) {
      mapped = true;
      bool all_numbers = true;
      for (const common::CsvCell& cell : cells)
        all_numbers = all_numbers && parse_number(cell.text).has_value();
      std::vector<bool> have(model.inputs.size(), false);
      for (std::size_t i = 0; i < model.inputs.size(); ++i) have[i] = fixed_values[i].has_value();
      if (!all_numbers) {  // a header row
        for (const common::CsvCell& cell : cells) {
          const auto index = input_index(model, cell.text);
          if (!index) csv_error(csv, row, cell.column, unknown_input_message(model, cell.text));
          if (have[*index] && !fixed_values[*index])
            csv_error(csv, row, cell.column, "input '" + cell.text + "' has two columns");
          if (fixed_values[*index])
            csv_error(csv, row, cell.column,
                      "input '" + cell.text + "' is both a column and given as name=value");
          have[*index] = true;
          column_input.push_back(*index);
        }
        for (bool h : have)
          if (!h)
            csv_error(csv, row, 1,
                      missing_inputs_message(model, have, "add a column for each to the header row"));
        continue;
      }
      for (const auto& v : fixed_values)
        if (v) throw InputError{"name=value arguments need a CSV file with a header row naming its columns"};
      for (std::size_t i = 0; i < model.inputs.size(); ++i) column_input.push_back(i);
    }
    if (cells.size() != column_input.size()) {
      const int column = cells.size() > column_input.size() ? cells[column_input.size()].column
                                                            : static_cast<int>(row.length + 1);
      csv_error(csv, row, column,
                "expected " + std::to_string(column_input.size()) + " values, found " +
                    std::to_string(cells.size()));
    }
    for (std::size_t i = 0; i < model.inputs.size(); ++i)
      if (fixed_values[i]) inputs[i] = *fixed_values[i];
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const auto value = parse_number(cells[c].text);
      if (!value)
        csv_error(
            csv, row, cells[c].column,
            "'" + cells[c].text + "' is not a number (input '" + model.inputs[column_input[c]].name + "')");
      inputs[column_input[c]] = *value;
    }
    rows.insert(rows.end(), inputs.begin(), inputs.end());
    ++evaluated_rows;
  }
  // Every row read and checked first, then all evaluated in one batch (the rows in file order,
  // lock-previous carrying from one to the next as before).
  const std::size_t no = model.outputs.size();
  const std::size_t row_count = evaluated_rows;
  std::vector<double> outputs(row_count * no);
  evaluator->evaluate_rows(rows, outputs);
  for (std::size_t r = 0; r < row_count; ++r) {
    for (std::size_t o = 0; o < no; ++o) result += (o ? "," : "") + full_precision(outputs[r * no + o]);
    result += "\n";
  }
  std::cout << result;  // only once every row was read and evaluated: no partial output
  return kSuccess;
}

int run_eval(const EvalOptions& options) {
  if (!options.csv.empty() && (options.trace || options.json))
    throw UsageError{"--csv writes CSV; it cannot be combined with --trace or --json"};
  check_engine(options.backend);
  if (options.trace && options.backend != "native") throw UsageError{"--trace needs --engine native"};
  check_assignment_syntax(options.assignments);

  const auto rulebase = load_rulebase_or_report(options.rulebase, std::cerr);
  if (!rulebase) return kFailure;
  const fuzzy::EngineModel& model = *rulebase->model;
  try {
    if (!options.csv.empty()) return run_csv(*rulebase, options);
    const auto values = parse_assignments(model, options.assignments);
    std::vector<bool> have(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) have[i] = values[i].has_value();
    for (bool h : have)
      if (!h) throw InputError{missing_inputs_message(model, have)};
    std::vector<double> inputs;
    for (const auto& v : values) inputs.push_back(*v);
    std::vector<double> outputs(model.outputs.size());
    fuzzy::Trace trace;
    if (options.trace) {
      const fuzzy::Engine engine = fuzzy::compile(model);
      fuzzy::Workspace workspace(engine);
      fuzzy::evaluate(engine, inputs, workspace, outputs, trace);
    } else {
      fuzzy::make_evaluator(options.backend, model, rulebase->format == "fll" ? rulebase->text : "")
          ->evaluate(inputs, outputs);
    }
    if (options.json)
      print_json(model, outputs, options.trace ? &trace : nullptr);
    else
      print_text(model, outputs, options.trace ? &trace : nullptr);
    return kSuccess;
  } catch (const InputError& e) {
    const bool formatted = e.message.rfind(options.csv + ":", 0) == 0 && !options.csv.empty();
    std::cerr << (formatted ? "" : "fuzzynav eval: error: ") << e.message << "\n";
    return kFailure;
  }
}

const CommandRegistration registration{Command{
    "eval", "Evaluate a rulebase at given inputs (name=value ... or --csv FILE); --trace shows the rules", 20,
    [](CLI::App& sub) -> Runner {
      auto options = std::make_shared<EvalOptions>();
      sub.add_option("rulebase", options->rulebase, "Rulebase file (.fll, .json, .fis, .fcl)")->required();
      sub.add_option("inputs", options->assignments, "Input values as name=value (every input needs one)");
      sub.add_flag(
          "--trace", options->trace,
          "Also show each input's term degrees, every rule's activation degree and the activated terms");
      sub.add_flag("--json", options->json,
                   "Print JSON: {\"outputs\": {...}} (with --trace also inputs, rules)");
      sub.add_option("--csv", options->csv,
                     "Evaluate every row of this CSV file (optional header row naming the inputs); "
                     "writes CSV to stdout");
      // --backend: the name before the other commands' --engine, kept as an alias.
      sub.add_option("--engine,--backend", options->backend, "Fuzzy engine: native (default) or fuzzylite");
      return [options] { return run_eval(*options); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
