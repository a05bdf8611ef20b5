// What `fuzzynav bench` and `fuzzynav bench-merge` share: loading a suite with its rulebase and
// vehicle into a batch context, the output directory's manifest (bench.json), and writing the
// summaries and the HTML report from a set of run records.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/rulebase_loader.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "sim/batch.hpp"
#include "sim/suite.hpp"
#include "vehicle/params.hpp"

namespace fuzzynav::app {

// A suite and everything its runs share. `context` points into this object: keep it in place
// (it is returned in a unique_ptr for that reason).
struct BenchInputs {
  sim::Suite suite;
  std::string suite_path;  // absolute
  vehicle::Params vehicle;
  LoadedRulebase rulebase;
  std::unique_ptr<fuzzy::Evaluator> navigator;
  std::unique_ptr<nav::Navigator> navigation;
  sim::BatchContext context;
  sim::Footprint footprint;
  // --integrator: every world's scenario gets it (absent: each world keeps its own).
  std::optional<sim::IntegratorChoice> integrator;
};

// The worlds as the bench runs them: with inputs.integrator applied.
void apply_integrator(sim::SuiteWorlds& worlds, const BenchInputs& inputs);

// Loads the suite, the rulebase (`rulebase` if given, else the suite's) and the vehicle (the
// suite's, else Table A1) and binds the navigator. nullptr after printing the reason to `err`.
// `integrator`: empty, or a name of sim::integrator_names().
std::unique_ptr<BenchInputs> load_bench_inputs(const std::string& suite_path, const std::string& rulebase,
                                               const std::string& engine, std::ostream& err,
                                               const std::string& integrator = {});

// DIR/bench.json: what a bench output directory was made from, so that --resume and bench-merge
// can check that runs belong together and bench-merge can draw the report's traces.
struct BenchManifest {
  std::string suite_path;
  std::string suite_name;
  std::string suite_fingerprint;   // of the suite file's text
  std::string inputs_fingerprint;  // of the rulebase, vehicle, engine and nominal speed
  std::string rulebase_path;
  std::string engine;
  std::vector<std::string> controllers;
  std::vector<double> mu;
  std::string shard;       // "K/N", empty for a whole suite
  std::string integrator;  // bench --integrator, empty when each world kept its own
  std::vector<std::string> merged_from;
};
BenchManifest make_manifest(const BenchInputs& inputs, const std::vector<std::string>& controllers,
                            const std::vector<double>& mu, const std::string& shard);
std::string manifest_json(const BenchManifest& manifest);
// nullopt and the reason in `error` when DIR/bench.json is missing or malformed.
std::optional<BenchManifest> read_manifest(const std::filesystem::path& directory, std::string& error);

// Writes DIR/summary.json, DIR/summary.md and DIR/report.html for the records (sorted first).
// With `inputs`, the report shows the `worst_count` worst worlds with the trace of every run made
// on them (re-run, deterministic); without, it lists them only.
void write_bench_outputs(const std::filesystem::path& directory, std::vector<sim::RunRecord>& records,
                         const BenchInputs* inputs, std::size_t worst_count, unsigned threads);

// The per controller x mu table printed at the end of a bench (plain text).
std::string configuration_table(const std::vector<sim::RunRecord>& sorted_records);

}  // namespace fuzzynav::app
