// SPDX-License-Identifier: GPL-3.0-or-later
// The rulebase writers (and the .fis reader, which builds a model directly: a .fis file has
// no rule text to compile).
#pragma once

#include <optional>

#include "dsl/detail/source.hpp"
#include "dsl/rulebase.hpp"

namespace fuzzynav::dsl::detail {

WriteResult write_fll(const fuzzy::EngineModel& model);
WriteResult write_json(const fuzzy::EngineModel& model);
WriteResult write_fis(const fuzzy::EngineModel& model);
WriteResult write_fcl(const fuzzy::EngineModel& model);

std::optional<fuzzy::EngineModel> read_fis(const SourceText& source, DiagnosticList& diagnostics);
std::optional<fuzzy::EngineModel> read_fcl(const SourceText& source, DiagnosticList& diagnostics);

// The text a writer puts for a rule: the rule's own text when it reads back as the same rule,
// else the canonical text built from its structure (format_rule).
std::string rule_text_for_writing(const fuzzy::Rule& rule, const fuzzy::EngineModel& model);

// Whether two rules have the same structure (propositions, hedges, program, consequents,
// weight); their texts may differ.
bool same_rule_structure(const fuzzy::Rule& a, const fuzzy::Rule& b);

// A diagnostic about the model as a whole (no file position), for writers.
Diagnostic model_diagnostic(Severity severity, std::string message);

}  // namespace fuzzynav::dsl::detail
