// SPDX-License-Identifier: GPL-3.0-or-later
// The inputs of an experiment's runs beyond the worlds: which rulebase, vehicle, engine and
// integrator (RunInputs, as a command line or a caller gives them), and those inputs loaded once
// for a suite (BenchInputs: the vehicle, the compiled navigator, the runs' shared context).
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include "experiment/rulebase_loader.hpp"
#include "experiment/runner.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "nav/navigator.hpp"
#include "sim/suite.hpp"
#include "vehicle/params.hpp"

namespace fuzzynav::experiment {

// What a command line (or a caller) chooses for every run of an experiment, each empty for "the
// suite's (or scenario's) own". One struct, so that a new input (a navigator file, say) is added
// in one place and reaches bench, sweep and tune alike.
struct RunInputs {
  std::string
      rulebase;  // rulebase file (.fll, .json, .fis); empty: the navigator's (--navigator), else the suite's
  std::string navigator;   // navigator file (docs/navigation.md); empty: the suite's, else the paper's
  std::string vehicle;     // vehicle file; empty: the suite's, else the built-in Table A1
  std::string engine;      // "native" or "fuzzylite"; empty: native
  std::string integrator;  // a name of sim::integrator_names(); empty: each world's own
};

// The text hashed into every run's fingerprint for a navigator and vehicle (BatchContext::
// fingerprint_inputs): the rulebase file's bytes (any format), the vehicle's parameters, the
// engine and the navigator (nav::to_json_text of its spec, every default filled in). A caller
// with an in-memory rulebase (tune) passes its file text (e.g. FLL written from the model) to get
// the fingerprints a bench of that file gets.
std::string fingerprint_inputs(std::string_view rulebase_text, const vehicle::Params& vehicle,
                               sim::EngineKind engine, const nav::Navigator& navigation);

// The shared context of runs: pointers into `vehicle`, `navigator` and `navigation`, which must
// outlive it.
BatchContext make_context(const vehicle::Params& vehicle, const fuzzy::Evaluator& navigator,
                          const nav::Navigator& navigation, sim::EngineKind engine, double nominal_speed,
                          std::string fingerprint_inputs);

// A suite and everything its runs share. `context` points into this object: keep it in place
// (it is returned in a unique_ptr for that reason).
struct BenchInputs {
  sim::Suite suite;
  std::string suite_path;    // absolute
  RunInputs given;           // as asked (paths absolute)
  std::string vehicle_path;  // the vehicle file used, absolute; empty: Table A1
  vehicle::Params vehicle;
  LoadedRulebase rulebase;
  std::unique_ptr<fuzzy::Evaluator> navigator;
  std::unique_ptr<nav::Navigator> navigation;
  std::string navigator_path;  // the navigator file used, absolute; empty: the paper's, built in
  BatchContext context;
  sim::Footprint footprint;
  // --integrator: every world's scenario gets it (absent: each world keeps its own).
  std::optional<sim::IntegratorChoice> integrator;
};

// Loads the suite, the navigator (`given.navigator`, else the suite's, else the paper's), the
// rulebase (by the precedence of choose_rulebase: `given.rulebase`, the given navigator's, the
// suite's, the suite navigator's), the vehicle (`given.vehicle`, else the suite's, else Table
// A1) and binds the navigator to the rulebase. nullptr after
// printing the reason to `err` (FILE:LINE:COL: error: ... where there is a position).
std::unique_ptr<BenchInputs> load_bench_inputs(const std::string& suite_path, const RunInputs& given,
                                               std::ostream& err);

// How the rulebase of a resolved scenario was chosen (docs/navigation.md: `--rulebase`, then the
// rulebase of a navigator given by `--navigator`, then the scenario's, then the scenario
// navigator's), so that a caller that edits the navigator (a sweep's navigator: pointers) can
// choose again with the edited one, as `fuzzynav run` would with the edited file.
struct RulebaseChoice {
  std::string rulebase_flag;      // --rulebase, absolute; empty: none
  bool navigator_flag = false;    // the navigator came from --navigator
  std::string scenario_rulebase;  // the scenario file's own `rulebase` (resolved path); empty: none

  // The rulebase a run with `navigator` in place of the resolved one uses.
  std::string with(const nav::NavigatorSpec& navigator) const;
  // Why `navigator`'s own rulebase is not the run's ("" when it is, or when it names none):
  // "--rulebase X" or "the scenario's rulebase X", which come first.
  std::string overridden_by(const nav::NavigatorSpec& navigator) const;
};

// A scenario with the run inputs applied, as `fuzzynav run` resolves it (what --dump-scenario
// prints): `inputs.engine`, `integrator`, `vehicle` and `navigator` replace the scenario's, and
// the rulebase is chosen by choose_rulebase (`inputs.rulebase`, the given navigator's, the
// scenario's, the scenario navigator's). False after printing why to `err` (a navigator file
// that does not read). `choice`, when given, receives how the rulebase was chosen.
bool resolve_run_inputs(sim::Scenario& scenario, const RunInputs& inputs, std::ostream& err,
                        RulebaseChoice* choice = nullptr);

// The worlds as the bench runs them: with inputs.integrator applied.
void apply_integrator(sim::SuiteWorlds& worlds, const BenchInputs& inputs);

}  // namespace fuzzynav::experiment
