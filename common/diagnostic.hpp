// SPDX-License-Identifier: GPL-3.0-or-later
// Diagnostics: what every reader reports about a file (rulebases, scenarios, vehicles, suites,
// expectations, CSV inputs). Shared by every module (fuzzynav::common).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fuzzynav::common {

enum class Severity { Error, Warning, Note };

struct Diagnostic {
  std::string file;  // as given by the user
  int line = 0;      // 1-based; 0 when the defect has no position (e.g. an empty file)
  int column = 0;    // 1-based, in bytes; 0 when unknown
  Severity severity = Severity::Error;
  std::string message;      // names what was expected and what was found
  std::string source_line;  // the offending line, for the caret display (may be empty)
  std::string json_path;    // for JSON inputs: e.g. "/inputs/2/terms/0/parameters" (may be empty)
};

// "FILE:LINE:COL: error: MESSAGE" followed, when there is a source line, by that line and a
// caret under the column. Lines longer than a screen are cut around the column.
std::string format(const Diagnostic& diagnostic);
std::string format(std::span<const Diagnostic> diagnostics);

// The diagnostics as a JSON array of {file, line, column, severity, message[, json_path]}.
std::string to_json(std::span<const Diagnostic> diagnostics);

bool has_errors(std::span<const Diagnostic> diagnostics);

std::string_view name_of(Severity severity);

// The candidate closest to `name` by edit distance (case-insensitive), if it is close enough
// to be a plausible misspelling; empty otherwise. Used for "did you mean 'NEAR'?".
std::string closest_name(std::string_view name, std::span<const std::string> candidates);
std::string closest_name(std::string_view name, std::span<const std::string_view> candidates);

// The 1-based line and column of byte `offset` in `text`, and the text of that line.
struct SourcePosition {
  int line = 1;
  int column = 1;
  std::string_view line_text;
};
SourcePosition position_of(std::string_view text, std::size_t offset);

// An error about `file` whose text is `text`, at byte `offset` (its line, column and source
// line filled in), with an optional JSON path.
Diagnostic diagnostic_at(std::string_view text, const std::string& file, std::size_t offset,
                         std::string message, std::string json_path = {});
// An error about `file` as a whole (no position).
Diagnostic file_error(const std::string& file, std::string message);

}  // namespace fuzzynav::common
