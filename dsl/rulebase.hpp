// SPDX-License-Identifier: GPL-3.0-or-later
// Reading and writing rulebases: FLL (fuzzylite's language), JSON, MATLAB/Octave .fis and FCL
// (IEC 61131-7, as fuzzylite and jFuzzyLogic read it).
//
// Every reader turns text into a `fuzzy::EngineModel` or a list of diagnostics
// (`FILE:LINE:COL: error: MESSAGE`); it never throws on bad input and never returns a partial
// model. Warnings (what fuzzylite accepts but is suspect) come with a model. The formats are
// documented in docs/rulebase-fll.md, docs/rulebase-json.md, docs/rulebase-fis.md and
// docs/rulebase-fcl.md.
//
// This header is light on purpose: no Boost, no JSON library.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/limits.hpp"
#include "dsl/diagnostic.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::dsl {

enum class Format { Fll, Json, Fis, Fcl };

// ".fll", ".json", ".fis", ".fcl" (case-insensitive); nullopt for anything else.
std::optional<Format> format_from_extension(const std::filesystem::path& path);
std::string_view extension_of(Format format);  // ".fll", ".json", ".fis", ".fcl"
std::string_view name_of(Format format);       // "FLL", "JSON", "FIS", "FCL"

// Limits on what a reader accepts; beyond them it reports one diagnostic instead of working
// (and, for the error count, stops reporting).
inline constexpr std::size_t kMaxFileBytes = common::kMaxTextFileBytes;  // 16 MiB
inline constexpr std::size_t kMaxLineBytes = 64u << 10;                  // 64 KiB per line (FLL, .fis)
inline constexpr std::size_t kMaxRuleBytes = 64u << 10;                  // one rule text (also in JSON)
inline constexpr std::size_t kMaxErrors = 50;                            // errors reported per file
// Counts a rulebase may hold (docs/reliability.md): beyond them the reader reports an error
// and returns no model, so no engine is built from it. The paper's navigator has 8 variables,
// 35 terms, 13 rules and resolution 100. The sampled values bound the engine's memory (each
// integral output keeps terms x resolution doubles: 10^7 are 80 MB).
inline constexpr std::size_t kMaxVariables = 1000;  // inputs + outputs
inline constexpr std::size_t kMaxTermsPerVariable = 1000;
inline constexpr std::size_t kMaxRules = 100'000;             // over all rule blocks
inline constexpr int kMaxResolution = 1'000'000;              // of an integral defuzzifier
inline constexpr std::size_t kMaxSampledValues = 10'000'000;  // sum over outputs of terms x resolution

struct LoadResult {
  std::optional<fuzzy::EngineModel> model;  // present iff there is no error
  std::vector<Diagnostic> diagnostics;      // errors, warnings and notes, in file order
  std::string text;  // load_rulebase: the file's bytes as read (once), for whatever else needs them
};

// Reads `path`, with the format taken from its extension. A missing, unreadable, binary,
// non-UTF-8, empty or too large file, or an unknown extension, is a diagnostic.
LoadResult load_rulebase(const std::filesystem::path& path);
LoadResult load_rulebase(const std::filesystem::path& path, Format format);

// Parses rulebase text; `file_name` is only used in diagnostics.
LoadResult parse_rulebase(std::string_view text, Format format, std::string_view file_name);

// ---------------------------------------------------------------------------------------------
// Writers. A conversion the target format cannot express exactly (a term type .fis lacks, a
// disabled rule in FLL, ...) is refused: `text` is then empty and `diagnostics` say why.

struct WriteResult {
  std::optional<std::string> text;
  std::vector<Diagnostic> diagnostics;
};

WriteResult write_rulebase(const fuzzy::EngineModel& model, Format format);

// ---------------------------------------------------------------------------------------------
// The rule language on its own: `if <antecedent> then <consequent> [with <weight>]`.
// Names are resolved against `variables_so_far` (antecedents over its inputs, consequents over
// its outputs). Diagnostics carry line 1 and the column within `text` (file name as given).

struct RuleResult {
  std::optional<fuzzy::Rule> rule;  // present iff there is no error
  std::vector<Diagnostic> diagnostics;
  // Whether the antecedent uses `and` / `or` (a rule block then needs a conjunction /
  // disjunction operator).
  bool uses_and = false;
  bool uses_or = false;
};

RuleResult parse_rule(std::string_view text, const fuzzy::EngineModel& variables_so_far,
                      std::string_view file_name = {});

// The canonical text of a rule from its structure (names looked up in `model`): e.g.
// "if x is very A and (y is B or y is C) then z is D with 0.5". Parentheses appear only where
// precedence needs them; the weight only when it is not 1.
std::string format_rule(const fuzzy::Rule& rule, const fuzzy::EngineModel& model);

}  // namespace fuzzynav::dsl
