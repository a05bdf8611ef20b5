// SPDX-License-Identifier: GPL-3.0-or-later
#include "dsl/detail/source.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "dsl/rulebase.hpp"

namespace fuzzynav::dsl::detail {

SourceText::SourceText(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i)
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
}

SourcePosition SourceText::position(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  const auto after = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const std::size_t line_index = static_cast<std::size_t>(after - line_starts_.begin()) - 1;
  const std::size_t start = line_starts_[line_index];
  std::size_t end = line_index + 1 < line_starts_.size() ? line_starts_[line_index + 1] - 1 : text_.size();
  SourcePosition position;
  position.line = static_cast<int>(line_index) + 1;
  position.column = static_cast<int>(offset - start) + 1;
  std::string_view line = text_.substr(start, end - start);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  position.line_text = line;
  return position;
}

Diagnostic SourceText::diagnostic(const Where& where, Severity severity, std::string message) const {
  Diagnostic d;
  d.file = file_;
  d.severity = severity;
  d.message = std::move(message);
  d.json_path = where.json_path;
  if (where.offset != kNoOffset) {
    const SourcePosition p = position(where.offset);
    d.line = p.line;
    d.column = p.column;
    d.source_line = std::string(p.line_text);
  }
  return d;
}

void DiagnosticList::error(const Where& where, std::string message) {
  add(source_->diagnostic(where, Severity::Error, std::move(message)));
}
void DiagnosticList::warning(const Where& where, std::string message) {
  add(source_->diagnostic(where, Severity::Warning, std::move(message)));
}
void DiagnosticList::note(const Where& where, std::string message) {
  add(source_->diagnostic(where, Severity::Note, std::move(message)));
}

void DiagnosticList::add(Diagnostic diagnostic) {
  if (diagnostic.severity == Severity::Error) {
    if (errors_ >= kMaxErrors) {
      truncated_ = true;
      return;
    }
    ++errors_;
  } else if (truncated_ || diagnostics_.size() >= 4 * kMaxErrors) {
    return;  // warnings and notes are capped too, so a pathological file stays readable
  }
  diagnostics_.push_back(std::move(diagnostic));
}

std::vector<Diagnostic> DiagnosticList::take() {
  std::stable_sort(diagnostics_.begin(), diagnostics_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    const bool a_positioned = a.line > 0, b_positioned = b.line > 0;
    if (a_positioned != b_positioned) return a_positioned;
    if (a.line != b.line) return a.line < b.line;
    return a.column < b.column;
  });
  if (truncated_) {
    Diagnostic note;
    note.file = source_->file();
    note.severity = Severity::Note;
    note.message = "too many errors; stopped after " + std::to_string(kMaxErrors);
    diagnostics_.push_back(std::move(note));
    truncated_ = false;
  }
  return std::move(diagnostics_);
}

namespace {
// Length of the UTF-8 sequence starting at `text[i]`, or 0 if it is not well-formed
// (overlong forms, surrogates and code points above U+10FFFF are rejected, RFC 3629).
std::size_t utf8_sequence_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // allowed range of the second byte
  if (lead < 0x80) return 1;
  if (lead >= 0xC2 && lead <= 0xDF)
    length = 2;
  else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  return length;
}

// The source line of a diagnostic about a bad byte, with every bad byte shown as '?' (one byte
// for one byte, so the caret still points at the right column).
Diagnostic printable(Diagnostic d) {
  std::string line;
  for (std::size_t i = 0; i < d.source_line.size();) {
    const unsigned char c = static_cast<unsigned char>(d.source_line[i]);
    const std::size_t length =
        (c < 0x20 && c != '\t') || c == 0x7F ? 0 : utf8_sequence_length(d.source_line, i);
    if (length == 0) {
      line += '?';
      ++i;
    } else {
      line.append(d.source_line, i, length);
      i += length;
    }
  }
  d.source_line = std::move(line);
  return d;
}

std::string hex_byte(unsigned char c) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "0x%02X", c);
  return buffer;
}
}  // namespace

bool check_text(const SourceText& source, DiagnosticList& diagnostics, std::size_t max_line_bytes) {
  const std::string_view text = source.text();
  // A NUL byte anywhere means a binary file: say so rather than list every odd byte.
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos) {
    diagnostics.error(
        {}, "binary file (NUL byte at offset " + std::to_string(nul) + "): a rulebase is UTF-8 text");
    return false;
  }
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      line_start = i + 1;
      ++i;
      continue;
    }
    if (max_line_bytes > 0 && i - line_start >= max_line_bytes) {
      std::size_t end = text.find('\n', i);
      if (end == std::string_view::npos) end = text.size();
      diagnostics.error({line_start, {}}, "line is " + std::to_string(end - line_start) +
                                              " bytes long, more than the limit of " +
                                              std::to_string(max_line_bytes) + ": this is not a rulebase");
      return false;
    }
    if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7F) {
      diagnostics.add(printable(source.diagnostic(
          {i, {}}, Severity::Error, "unexpected control character " + hex_byte(c) + ": a rulebase is text")));
      return false;
    }
    const std::size_t length = utf8_sequence_length(text, i);
    if (length == 0) {
      diagnostics.add(printable(
          source.diagnostic({i, {}}, Severity::Error,
                            "invalid UTF-8 (byte " + hex_byte(c) + "): a rulebase must be UTF-8 text")));
      return false;
    }
    i += length;
  }
  return true;
}

bool is_blank(std::string_view text) {
  return std::all_of(text.begin(), text.end(),
                     [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; });
}

std::string quote_token(std::string_view token) {
  constexpr std::size_t kMax = 40;
  if (token.size() <= kMax) return "'" + std::string(token) + "'";
  std::size_t cut = kMax;
  // Do not cut a UTF-8 sequence in half.
  while (cut > 0 && (static_cast<unsigned char>(token[cut]) & 0xC0) == 0x80) --cut;
  return "'" + std::string(token.substr(0, cut)) + "...'";
}

}  // namespace fuzzynav::dsl::detail
