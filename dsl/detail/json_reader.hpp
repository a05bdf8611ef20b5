// SPDX-License-Identifier: GPL-3.0-or-later
// Reads a JSON rulebase into a Spec (docs/rulebase-json.md): JSON syntax errors at their line
// and column, then type and key errors at their JSON path (and line and column).
#pragma once

#include <optional>

#include "dsl/detail/source.hpp"
#include "dsl/detail/spec.hpp"

namespace fuzzynav::dsl::detail {

std::optional<EngineSpec> read_json(const SourceText& source, DiagnosticList& diagnostics);

}  // namespace fuzzynav::dsl::detail
