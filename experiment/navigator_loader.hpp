// What `run`, `compare` and `bench` share: loading the vehicle and the navigator (rulebase,
// binding to the six navigator inputs, and one evaluator of the chosen engine) that a scenario
// or a suite names, each error reported once as FILE:LINE:COL (or FILE: error: ...).
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include "experiment/rulebase_loader.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "sim/run.hpp"
#include "vehicle/params.hpp"

namespace fuzzynav::experiment {

struct NavigatorSources {
  std::string origin;       // the scenario or suite file, named when it names no rulebase
  std::string origin_kind;  // "scenario" or "suite"
  std::string vehicle;      // vehicle file; empty: the built-in Table A1
  std::string rulebase;     // rulebase file; empty is an error naming `origin`
  std::string engine;       // "native" or "fuzzylite"; empty: native
};

struct LoadedNavigator {
  vehicle::Params vehicle;
  LoadedRulebase rulebase;
  std::unique_ptr<fuzzy::Evaluator> navigator;  // a prototype: each run clones it
  sim::NavigatorBinding binding;
  std::string engine;  // the backend's name
};

// Loads the vehicle and the rulebase, binds the navigator and builds its evaluator. The
// rulebase is compiled once: by the native evaluator itself, or (fuzzylite) once to check that
// the native engine takes it too. std::nullopt after printing the reason to `err`.
std::optional<LoadedNavigator> load_navigator(const NavigatorSources& sources, std::ostream& err);

}  // namespace fuzzynav::experiment
