// SPDX-License-Identifier: GPL-3.0-or-later
// The compile pass: a Spec (what the file says, with positions) -> a fuzzy::EngineModel.
// Resolves names, checks every value, and reports all errors and warnings it finds.
#pragma once

#include <optional>

#include "dsl/detail/source.hpp"
#include "dsl/detail/spec.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::dsl::detail {

// The model, or nullopt when `diagnostics` has errors (from this pass or an earlier one).
std::optional<fuzzy::EngineModel> compile(const EngineSpec& spec, DiagnosticList& diagnostics);

// "line 12" (or the JSON path) of `where`, for messages like "first declared at line 12".
std::string place_of(const Where& where, const SourceText& source);

}  // namespace fuzzynav::dsl::detail
