// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/diagnostic.hpp"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

namespace fuzzynav::common {

std::string_view name_of(Severity severity) {
  switch (severity) {
    case Severity::Error:
      return "error";
    case Severity::Warning:
      return "warning";
    case Severity::Note:
      return "note";
  }
  return "error";
}

std::string format(const Diagnostic& d) {
  std::string out = d.file.empty() ? std::string("<input>") : d.file;
  if (d.line > 0) {
    out += ":" + std::to_string(d.line);
    if (d.column > 0) out += ":" + std::to_string(d.column);
  }
  out += ": ";
  out += name_of(d.severity);
  out += ": ";
  out += d.message;
  if (!d.json_path.empty()) out += " (at " + d.json_path + ")";
  out += "\n";
  if (!d.source_line.empty() && d.line > 0) {
    // Show at most ~100 bytes of the line around the column, so a huge one-line file stays
    // readable; tabs are kept so the caret lines up with the source in a terminal.
    constexpr std::size_t kWindow = 100;
    const std::size_t column = d.column > 0 ? static_cast<std::size_t>(d.column - 1) : 0;
    std::size_t begin = 0;
    if (d.source_line.size() > kWindow && column > kWindow / 2)
      begin = std::min(column - kWindow / 2, d.source_line.size() - std::min(d.source_line.size(), kWindow));
    std::string_view shown = std::string_view(d.source_line).substr(begin, kWindow);
    std::string prefix = begin > 0 ? "..." : "";
    out += "  " + prefix + std::string(shown) + (begin + shown.size() < d.source_line.size() ? "..." : "") +
           "\n";
    if (d.column > 0) {
      std::string pad = "  " + std::string(prefix.size(), ' ');
      for (std::size_t i = begin; i < column && i < begin + shown.size(); ++i)
        pad += d.source_line[i] == '\t' ? '\t' : ' ';
      out += pad + "^\n";
    }
  }
  return out;
}

std::string format(std::span<const Diagnostic> diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics) out += format(d);
  return out;
}

std::string to_json(std::span<const Diagnostic> diagnostics) {
  nlohmann::json array = nlohmann::json::array();
  for (const Diagnostic& d : diagnostics) {
    nlohmann::json entry = {{"file", d.file},
                            {"line", d.line},
                            {"column", d.column},
                            {"severity", std::string(name_of(d.severity))},
                            {"message", d.message}};
    if (!d.json_path.empty()) entry["json_path"] = d.json_path;
    array.push_back(std::move(entry));
  }
  // Messages may quote bytes of a non-UTF-8 file: replace them rather than throw.
  return array.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

bool has_errors(std::span<const Diagnostic> diagnostics) {
  return std::any_of(diagnostics.begin(), diagnostics.end(),
                     [](const Diagnostic& d) { return d.severity == Severity::Error; });
}

namespace {
// Optimal string alignment distance (Levenshtein plus adjacent transpositions, so "rnage" is
// one edit from "range"), case-insensitive.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const auto same = [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
  };
  std::vector<std::size_t> before(b.size() + 1), previous(b.size() + 1), current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      current[j] = std::min(
          {previous[j] + 1, current[j - 1] + 1, previous[j - 1] + (same(a[i - 1], b[j - 1]) ? 0 : 1)});
      if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1]))
        current[j] = std::min(current[j], before[j - 2] + 1);
    }
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[b.size()];
}

template <typename Range>
std::string closest(std::string_view name, const Range& candidates) {
  if (name.size() > 256) return {};  // no suggestion for absurd tokens
  std::string best;
  std::size_t best_distance = std::string_view::npos;
  for (const auto& candidate : candidates) {
    const std::string_view c(candidate);
    const std::size_t d = edit_distance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = std::string(c);
    }
  }
  // Plausible misspelling: at most a third of the longer name wrong (at least one edit).
  const std::size_t longest = std::max(name.size(), best.size());
  if (best.empty() || best_distance == 0 || best_distance > std::max<std::size_t>(1, longest / 3)) return {};
  return best;
}
}  // namespace

std::string closest_name(std::string_view name, std::span<const std::string> candidates) {
  return closest(name, candidates);
}
std::string closest_name(std::string_view name, std::span<const std::string_view> candidates) {
  return closest(name, candidates);
}

SourcePosition position_of(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  SourcePosition position;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++position.line;
      line_start = i + 1;
    }
  }
  position.column = static_cast<int>(offset - line_start) + 1;
  std::size_t line_end = text.find('\n', line_start);
  if (line_end == std::string_view::npos) line_end = text.size();
  std::string_view line = text.substr(line_start, line_end - line_start);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  position.line_text = line;
  return position;
}

Diagnostic diagnostic_at(std::string_view text, const std::string& file, std::size_t offset,
                         std::string message, std::string json_path) {
  Diagnostic d;
  d.file = file;
  const SourcePosition position = position_of(text, offset);
  d.line = position.line;
  d.column = position.column;
  d.source_line = std::string(position.line_text);
  d.message = std::move(message);
  d.json_path = std::move(json_path);
  return d;
}

Diagnostic file_error(const std::string& file, std::string message) {
  Diagnostic d;
  d.file = file;
  d.message = std::move(message);
  return d;
}

}  // namespace fuzzynav::common
