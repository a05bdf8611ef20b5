// SPDX-License-Identifier: GPL-3.0-or-later
// Reads FLL text into a Spec (syntax errors and section/key errors go to `diagnostics`).
#pragma once

#include "dsl/detail/source.hpp"
#include "dsl/detail/spec.hpp"

namespace fuzzynav::dsl::detail {

EngineSpec read_fll(const SourceText& source, DiagnosticList& diagnostics);

}  // namespace fuzzynav::dsl::detail
