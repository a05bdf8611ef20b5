// SPDX-License-Identifier: GPL-3.0-or-later
// What `run`, `compare` and `bench` share: loading the vehicle and the navigator that a scenario
// or a suite names: the navigator file (nav/navigator.hpp; none: the paper's navigator), its
// rulebase, the binding of the two, and one evaluator of the chosen engine. Each error is
// reported once as FILE:LINE:COL (or FILE: error: ...).
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include "experiment/rulebase_loader.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "nav/navigator.hpp"
#include "sim/run.hpp"
#include "vehicle/params.hpp"

namespace fuzzynav::experiment {

struct NavigatorSources {
  std::string origin;       // the scenario or suite file, named when no rulebase is found
  std::string origin_kind;  // "scenario" or "suite"
  std::string vehicle;      // vehicle file; empty: the built-in Table A1
  std::string rulebase;     // rulebase file; empty: the navigator's (none is an error naming `origin`)
  std::string navigator;    // navigator file; empty: the paper's navigator (built in)
  std::string engine;       // "native" or "fuzzylite"; empty: native
  // A navigator already read (a sweep point's edited document): used instead of reading
  // `navigator` (which then only names it).
  const nav::NavigatorSpec* spec = nullptr;
};

struct LoadedNavigator {
  vehicle::Params vehicle;
  LoadedRulebase rulebase;
  std::unique_ptr<fuzzy::Evaluator> navigator;  // the rulebase's evaluator, a prototype: each run clones it
  std::unique_ptr<nav::Navigator> navigation;   // the compiled navigator (its address stays put)
  std::string navigator_path;                   // the navigator file; empty: the built-in paper navigator
  std::string engine;                           // the backend's name
};

// Reads a navigator file, printing its diagnostics to `err`: std::nullopt on an error.
std::optional<nav::NavigatorSpec> read_navigator_or_report(const std::string& path, std::ostream& err);

// The rulebase a run uses, by the precedence of docs/navigation.md: `--rulebase`, then the
// rulebase of a navigator given by `--navigator`, then the scenario's (suite's) `rulebase`,
// then the rulebase of the scenario's (suite's) navigator. Empty when none names one.
std::string choose_rulebase(const std::string& rulebase_flag, const nav::NavigatorSpec* navigator_flag,
                            const std::string& file_rulebase, const nav::NavigatorSpec* file_navigator);

// Loads the vehicle, the navigator and its rulebase, binds them and builds the evaluator. The
// rulebase is compiled once: by the native evaluator itself, or (fuzzylite) once to check that
// the native engine takes it too. std::nullopt after printing the reason to `err`.
std::optional<LoadedNavigator> load_navigator(const NavigatorSources& sources, std::ostream& err);

}  // namespace fuzzynav::experiment
