// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/csv.hpp"

#include <utility>

#include "common/text_file.hpp"

namespace fuzzynav::common {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

}  // namespace

Diagnostic csv_diagnostic(const CsvFile& csv, const CsvRow& row, int column, std::string message) {
  Diagnostic d;
  d.file = csv.file;
  d.line = row.line;
  d.column = column;
  d.message = std::move(message);
  d.source_line = std::string(csv.line_text(row));
  return d;
}

CsvFile parse_csv(std::string text, const std::string& file) {
  CsvFile csv;
  csv.file = file;
  csv.text = std::move(text);
  std::string_view all(csv.text);
  std::size_t start = 0;
  if (all.substr(0, 3) == "\xEF\xBB\xBF") start = 3;
  int line_number = 0;
  while (start < all.size()) {
    std::size_t end = all.find('\n', start);
    if (end == std::string_view::npos) end = all.size();
    ++line_number;
    std::string_view line = all.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    start = end + 1;
    bool blank = true;
    for (char c : line) blank = blank && (is_blank(c) || c == '\r');
    if (blank) continue;

    CsvRow row;
    row.line = line_number;
    row.offset = static_cast<std::size_t>(line.data() - all.data());
    row.length = line.size();
    const auto fail = [&](std::size_t at, std::string message) {
      csv.error = csv_diagnostic(csv, row, static_cast<int>(at + 1), std::move(message));
      csv.rows.clear();
      return std::move(csv);
    };
    std::size_t i = 0;
    for (;;) {
      while (i < line.size() && is_blank(line[i])) ++i;
      CsvCell cell;
      cell.column = static_cast<int>(i + 1);
      if (i < line.size() && line[i] == '"') {
        const std::size_t open = i++;
        bool closed = false;
        while (i < line.size()) {
          if (line[i] == '"') {
            if (i + 1 < line.size() && line[i + 1] == '"') {
              cell.text += '"';
              i += 2;
              continue;
            }
            closed = true;
            ++i;
            break;
          }
          cell.text += line[i++];
        }
        if (!closed) return fail(open, "unterminated quoted cell (a quoted cell ends on its line)");
        while (i < line.size() && is_blank(line[i])) ++i;
        if (i < line.size() && line[i] != ',')
          return fail(i, "unexpected text after a quoted cell (expected ',' or the end of the line)");
      } else {
        const std::size_t from = i;
        while (i < line.size() && line[i] != ',') ++i;
        std::size_t to = i;
        while (to > from && is_blank(line[to - 1])) --to;
        cell.text = std::string(line.substr(from, to - from));
      }
      row.cells.push_back(std::move(cell));
      if (i >= line.size()) break;
      ++i;  // the comma
    }
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

CsvFile read_csv_file(const std::filesystem::path& path, std::size_t limit_bytes, std::string_view what) {
  TextFile read = read_text_file(path, limit_bytes, what);
  if (!read.ok()) {
    CsvFile csv;
    csv.file = path.string();
    csv.error = std::move(read.error);
    return csv;
  }
  return parse_csv(std::move(read.text), path.string());
}

}  // namespace fuzzynav::common
