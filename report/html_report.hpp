// SPDX-License-Identifier: GPL-3.0-or-later
// The self-contained HTML report: one file, inline CSS and inline SVG figures, no script and no
// external reference, so it opens offline in any browser. Figures are SVG documents made by
// report/map.* or the plotting library; the report only arranges them with headings, text and
// tables. Also the plain-text rendering of the same tables for the terminal.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fuzzynav::report {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // Columns aligned right (numbers), by index; the others align left.
  std::vector<bool> numeric;
};

// One column of a side-by-side comparison: its name and its (metric, formatted value) pairs.
struct MetricColumn {
  std::string name;
  std::vector<std::pair<std::string, std::string>> values;
};

// Metrics side by side: a first column "metric", then one column per MetricColumn; the rows are
// the metric names in the order they first appear; a metric a column lacks shows "-".
Table side_by_side(std::span<const MetricColumn> columns);

// The table as aligned plain text (for `fuzzynav compare` on a terminal).
std::string format_text_table(const Table& table);

// A number for tables: `decimals` places, "-" for NaN, "inf"/"-inf" for infinities.
std::string format_number(double value, int decimals = 3);

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);

  void add_heading(std::string_view text, int level = 2);  // level 2 or 3
  void add_paragraph(std::string_view text);               // plain text, escaped
  // An inline SVG figure (a complete <svg> document made by this project) with a caption.
  void add_figure(std::string_view svg, std::string_view caption);
  // Several figures side by side in one row (e.g. the two controllers' maps).
  void add_figure_row(std::span<const std::pair<std::string, std::string>> svgs_and_captions);
  void add_table(const Table& table, std::string_view caption = {});
  // Key-value facts (scenario, rulebase, versions) as a two-column list.
  void add_facts(std::span<const std::pair<std::string, std::string>> facts);
  // HTML made by this project's code (trusted, not escaped): for future sections.
  void add_html(std::string_view html);

  std::string str() const;  // the complete document

 private:
  std::string title_;
  std::string body_;
  int figures_ = 0;  // figures added: each one's SVG ids get the prefix "f<n>-"
};

}  // namespace fuzzynav::report
