// SPDX-License-Identifier: GPL-3.0-or-later
// Reading CSV files (eval --csv, tuning data): through the bounded text reader, so a pipe, a
// device or a huge file is refused at its limit while reading; rows and cells keep their line
// and column for diagnostics.
//
// The dialect: cells separated by ','; a cell may be quoted ("a, b" holds a comma, "" is a
// quote); spaces and tabs around a cell are ignored; "\n" or "\r\n" ends a row (a quoted cell
// does not span lines); blank lines are skipped; a UTF-8 byte order mark at the start is
// ignored (positions are then as an editor shows them).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/diagnostic.hpp"

namespace fuzzynav::common {

// CSV files hold every row in memory (and the values derived from them): 64 MiB, the limit of
// the largest hand-written inputs (scenarios).
inline constexpr std::size_t kMaxCsvFileBytes = 64u << 20;

struct CsvCell {
  std::string text;  // unquoted, trimmed
  int column = 1;    // 1-based byte column of the cell's first character (its quote, if quoted)
};

struct CsvRow {
  int line = 0;                // 1-based line number
  std::size_t offset = 0;      // where the line starts in CsvFile::text
  std::size_t length = 0;      // its length, without the line ending
  std::vector<CsvCell> cells;  // at least one
};

struct CsvFile {
  std::string file;
  std::string text;                 // the file's bytes (BOM included)
  std::vector<CsvRow> rows;         // the non-blank lines, in order
  std::optional<Diagnostic> error;  // why the file could not be read or split (positioned)
  bool ok() const { return !error.has_value(); }
  // The whole line of `row`, for diagnostics.
  std::string_view line_text(const CsvRow& row) const {
    return std::string_view(text).substr(row.offset, row.length);
  }
};

// Splits `text` (named `file` in diagnostics). An unterminated quote, or text after a closing
// quote, is an error at its position.
CsvFile parse_csv(std::string text, const std::string& file);

// Reads `path` (at most `limit_bytes`, see read_text_file) and splits it. `what` names the file
// in messages ("CSV file").
CsvFile read_csv_file(const std::filesystem::path& path, std::size_t limit_bytes = kMaxCsvFileBytes,
                      std::string_view what = "CSV file");

// An error at a cell or a row of `csv` (line, column, source line filled in).
Diagnostic csv_diagnostic(const CsvFile& csv, const CsvRow& row, int column, std::string message);

}  // namespace fuzzynav::common
