// SPDX-License-Identifier: GPL-3.0-or-later
// The bridge between the rulebase model and fuzzylite 6 (the reference engine).
//
// This header does not include fuzzylite's headers (they are heavy and leak macros); it only
// forward-declares fl::Engine. Code that calls member functions of the fl::Engine includes
// <fl/Headers.h> itself and links PkgConfig::FUZZYLITE.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzzy_engine/model.hpp"

namespace fl {
class Engine;
}

namespace fuzzynav::fuzzy {

// fuzzylite could not import a rulebase, a rule did not load, or a model uses something the
// other side cannot express. The message says what and where (rule text, variable name).
struct FuzzyliteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FuzzyliteEngineDeleter {
  void operator()(fl::Engine* engine) const noexcept;
};
using FuzzyliteEngine = std::unique_ptr<fl::Engine, FuzzyliteEngineDeleter>;

// fuzzylite's own FllImporter on FLL text. Unlike the importer alone, this fails loudly: it
// throws FuzzyliteError when the importer throws, when any rule did not load (the importer
// only prints to stdout and leaves such a rule unloaded; its message is captured and
// included), and when a variable has no `range:` (fuzzylite silently uses -inf..inf).
// `source_name` (a file name) prefixes the messages.
FuzzyliteEngine fuzzylite_from_fll(std::string_view fll_text, std::string_view source_name = "<fll>");

// An fl::Engine built directly from a model through fuzzylite's API (parameters are passed as
// doubles, exactly; rules are handed to fuzzylite's rule parser as text written by
// fuzzylite_rule_text). Throws FuzzyliteError if fuzzylite rejects a rule.
FuzzyliteEngine fuzzylite_from_model(const EngineModel& model);

// The model of an fl::Engine: every variable, term, operator and rule, names resolved to
// indices (a Function term's program from fuzzylite's own parse tree; an output variable in
// an antecedent as a VariableKind::Output proposition). Throws FuzzyliteError for what the
// model cannot express (a rule that is not loaded, a custom term, hedge or defuzzifier).
EngineModel model_from_fuzzylite(const fl::Engine& engine);

// A rule of `model` in fuzzylite's rule language (every `and`/`or` parenthesized, no
// `with` clause: fuzzylite_from_model sets weights exactly).
std::string fuzzylite_rule_text(const EngineModel& model, const Rule& rule);

}  // namespace fuzzynav::fuzzy
