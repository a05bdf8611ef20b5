// SPDX-License-Identifier: GPL-3.0-or-later
// The one seam through which every command loads a rulebase file.
//
// It reads FLL, JSON and .fis files through dsl/'s own parser (`dsl::load_rulebase`), so every
// command reports the same FILE:LINE:COL diagnostics as `fuzzynav validate`.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "dsl/diagnostic.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::experiment {

struct LoadedRulebase {
  std::optional<fuzzy::EngineModel> model;   // absent when the diagnostics hold an error
  std::vector<dsl::Diagnostic> diagnostics;  // errors and warnings, in file order
  std::string path;
  std::string format;  // "fll", "json" or "fis" (from the extension)
  std::string text;    // the file's contents (e.g. FLL handed to the fuzzylite backend)
};

LoadedRulebase load_rulebase(const std::string& path);

// Loads `path`; prints its diagnostics (warnings too) to `err` as FILE:LINE:COL: messages and
// returns std::nullopt if there was an error, in which case the command exits with status 1.
// With `compile_check`, the model is also compiled once, so that a model the engine rejects is
// reported here (a caller that compiles it anyway, e.g. into a native evaluator, passes false
// and reports fuzzy::CompileError itself).
std::optional<LoadedRulebase> load_rulebase_or_report(const std::string& path, std::ostream& err,
                                                      bool compile_check = true);

}  // namespace fuzzynav::experiment
