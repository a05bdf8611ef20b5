// SPDX-License-Identifier: GPL-3.0-or-later
// A source text with a line index, and the list of diagnostics reported against it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "dsl/diagnostic.hpp"

namespace fuzzynav::dsl::detail {

inline constexpr std::size_t kNoOffset = static_cast<std::size_t>(-1);

// Where something was written: a byte offset into the source text (kNoOffset when unknown)
// and, for JSON inputs, the JSON pointer of the value.
struct Where {
  std::size_t offset = kNoOffset;
  std::string json_path;
};

class SourceText {
 public:
  SourceText(std::string_view text, std::string file);

  std::string_view text() const { return text_; }
  const std::string& file() const { return file_; }

  // 1-based line and column (in bytes) of `offset`, and the text of that line.
  SourcePosition position(std::size_t offset) const;
  Diagnostic diagnostic(const Where& where, Severity severity, std::string message) const;

 private:
  std::string_view text_;
  std::string file_;
  std::vector<std::size_t> line_starts_;
};

// Collects diagnostics for one file; stops recording errors after kMaxErrors (with a note).
class DiagnosticList {
 public:
  explicit DiagnosticList(const SourceText& source) : source_(&source) {}

  void error(const Where& where, std::string message);
  void warning(const Where& where, std::string message);
  void note(const Where& where, std::string message);
  void add(Diagnostic diagnostic);  // already positioned (e.g. from a rule parsed on its own)

  bool has_errors() const { return errors_ > 0; }
  std::size_t error_count() const { return errors_; }
  const SourceText& source() const { return *source_; }

  // The diagnostics sorted by position (stable; unpositioned ones last).
  std::vector<Diagnostic> take();

 private:
  const SourceText* source_;
  std::vector<Diagnostic> diagnostics_;
  std::size_t errors_ = 0;
  bool truncated_ = false;
};

// Checks that `text` is something a reader should look at: not binary, valid UTF-8, no control
// characters but tab, CR and LF, and (when `max_line_bytes` is non-zero) no line longer than
// that. Reports the first problem and returns false.
bool check_text(const SourceText& source, DiagnosticList& diagnostics, std::size_t max_line_bytes);

// `text` is empty or only blanks.
bool is_blank(std::string_view text);

// Quotes a token for a message: 'abc', shortened to 40 bytes.
std::string quote_token(std::string_view token);

}  // namespace fuzzynav::dsl::detail
