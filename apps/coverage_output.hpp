// SPDX-License-Identifier: GPL-3.0-or-later
// `fuzzynav validate --coverage`: runs the coverage analysis of fuzzy_engine/coverage.hpp on a
// loaded rulebase and turns its report into text, JSON and one warning per finding.
//
// Kept out of cmd_validate.cpp so that the validate command only gains a hook: it calls
// `check_coverage` for each file that loaded and prints what comes back.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dsl/diagnostic.hpp"
#include "fuzzy_engine/coverage.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::app {

struct CoverageCheckOptions {
  double threshold = 0.1;
  std::size_t samples = 1'000'000;
  std::uint64_t seed = 1;
  std::size_t box_budget = 300'000;
  std::optional<std::string> mirror_spec;  // --mirror; overrides the rulebase's properties.mirror
  std::size_t max_boxes = 10;              // boxes listed per kind (0: all)
  // --time-limit: seconds the analysis of one file may take; then it ends with a partial,
  // marked result (0: no limit).
  double time_limit_s = 120.0;
};

// The largest --samples and --budget (docs/reliability.md): the sampled part takes about a
// microsecond per sample and rule; the exact part holds its search tree in memory (a few
// hundred bytes per evaluation, within fuzzy::kDefaultCoverageMemoryBytes).
inline constexpr std::size_t kMaxCoverageSamples = 100'000'000;
inline constexpr std::size_t kMaxCoverageBudget = 10'000'000;

struct CoverageCheck {
  std::vector<dsl::Diagnostic> diagnostics;  // one warning per finding; an error if the check could not run
  std::string text;                          // the text report (empty when the check could not run)
  std::optional<fuzzy::CoverageReport> report;
  std::optional<fuzzy::MirrorMap> mirror;
};

// The mirror map declared in the model's properties: dsl::declared_mirror (dsl/mirror.hpp).

// Runs the analysis on `model`, read from `file` whose text is `source` (it points warnings at
// rule lines). A
// malformed properties.mirror or a model the analysis cannot take gives an error diagnostic and
// no report; a bad --mirror spec throws UsageError (exit status 2).
CoverageCheck check_coverage(const fuzzy::EngineModel& model, const std::string& file,
                             std::string_view source, const CoverageCheckOptions& options);

// The report as a JSON object (the `coverage` field of `validate --json`).
nlohmann::json coverage_json(const fuzzy::EngineModel& model, const fuzzy::CoverageReport& report,
                             const fuzzy::MirrorMap* mirror, std::size_t max_boxes);

// The report as text, for a terminal.
std::string coverage_text(const fuzzy::EngineModel& model, const fuzzy::CoverageReport& report,
                          const fuzzy::MirrorMap* mirror, std::size_t max_boxes);

// "8" in a rulebase with one rule block, "2/3" (block/rule, 1-based) otherwise.
std::string rule_name(const fuzzy::EngineModel& model, const fuzzy::RuleRef& rule);

}  // namespace fuzzynav::app
