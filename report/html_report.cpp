// SPDX-License-Identifier: GPL-3.0-or-later
#include "report/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "report/detail/number.hpp"
#include "report/svg.hpp"

namespace fuzzynav::report {

Table side_by_side(std::span<const MetricColumn> columns) {
  Table table;
  table.header.push_back("metric");
  table.numeric.push_back(false);
  std::vector<std::string> metrics;
  for (const MetricColumn& column : columns) {
    table.header.push_back(column.name);
    table.numeric.push_back(true);
    for (const auto& [metric, value] : column.values)
      if (std::find(metrics.begin(), metrics.end(), metric) == metrics.end()) metrics.push_back(metric);
  }
  for (const std::string& metric : metrics) {
    std::vector<std::string> row{metric};
    for (const MetricColumn& column : columns) {
      const auto found = std::find_if(column.values.begin(), column.values.end(),
                                      [&](const auto& entry) { return entry.first == metric; });
      row.push_back(found == column.values.end() ? "-" : found->second);
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

namespace {
// Display width of UTF-8 text: code points, not bytes (continuation bytes do not count).
std::size_t display_width(std::string_view text) {
  std::size_t width = 0;
  for (unsigned char c : text) width += (c & 0xC0) != 0x80 ? 1 : 0;
  return width;
}
}  // namespace

std::string format_text_table(const Table& table) {
  std::size_t columns = table.header.size();
  for (const auto& row : table.rows) columns = std::max(columns, row.size());
  std::vector<std::size_t> widths(columns, 0);
  auto measure = [&](const std::vector<std::string>& row) {
    for (std::size_t i = 0; i < row.size(); ++i) widths[i] = std::max(widths[i], display_width(row[i]));
  };
  measure(table.header);
  for (const auto& row : table.rows) measure(row);
  auto render = [&](const std::vector<std::string>& row) {
    std::string line;
    for (std::size_t i = 0; i < columns; ++i) {
      const std::string cell = i < row.size() ? row[i] : "";
      const std::string pad(widths[i] - display_width(cell), ' ');
      const bool right = i < table.numeric.size() && table.numeric[i];
      if (i > 0) line += "  ";
      line += right ? pad + cell : cell + pad;
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    return line + "\n";
  };
  std::string out = render(table.header);
  std::size_t total = 0;
  for (std::size_t w : widths) total += w;
  out += std::string(total + 2 * (columns > 0 ? columns - 1 : 0), '-') + "\n";
  for (const auto& row : table.rows) out += render(row);
  return out;
}

std::string format_number(double value, int decimals) {
  if (std::isnan(value)) return "-";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // Bounded width: a value beyond a billion (a diverging run's path length, 4.3e217 m) in
  // fixed notation would be a 200-digit table cell.
  if (std::fabs(value) >= 1e9) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3e", value);
    return buffer;
  }
  return detail::fixed_text(value, std::clamp(decimals, 0, 12));
}

namespace {
const char* kStyle = R"(
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 24px auto;
       max-width: 1200px; padding: 0 16px; color: #222; line-height: 1.4; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; margin-top: 1.6em; border-bottom: 1px solid #ddd; padding-bottom: 0.2em; }
h3 { font-size: 1.05em; margin-top: 1.2em; }
figure { margin: 12px 0; }
figure svg { max-width: 100%; height: auto; }
figcaption { font-size: 0.9em; color: #555; margin-top: 4px; }
.row { display: flex; flex-wrap: wrap; gap: 16px; }
.row figure { flex: 1 1 420px; }
table { border-collapse: collapse; margin: 8px 0 4px; font-size: 0.95em; }
th, td { border: 1px solid #ddd; padding: 4px 10px; }
th { background: #f3f3f3; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
caption { caption-side: bottom; font-size: 0.9em; color: #555; text-align: left; padding-top: 4px; }
dl.facts { display: grid; grid-template-columns: max-content auto; gap: 2px 16px; font-size: 0.95em; }
dl.facts dt { font-weight: 600; }
dl.facts dd { margin: 0; font-family: ui-monospace, monospace; word-break: break-all; }
)";
}  // namespace

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::add_heading(std::string_view text, int level) {
  const std::string tag = level <= 2 ? "h2" : "h3";
  body_ += "<" + tag + ">" + xml_escape(text) + "</" + tag + ">\n";
}

void HtmlReport::add_paragraph(std::string_view text) { body_ += "<p>" + xml_escape(text) + "</p>\n"; }

// An SVG's ids (clip paths, gradients) are unique within that SVG only (SvgDocument::unique_id);
// inline in one HTML page they share one id space, and a second chart's url(#clip0) would
// resolve to the first chart's clip rectangle (its curves cut off). Every id, and every
// reference to one (url(#...), href="#..."), gets the figure's own prefix.
namespace {
std::string with_prefixed_ids(std::string_view svg, std::string_view prefix) {
  std::string out;
  out.reserve(svg.size() + 64);
  static constexpr std::string_view kMarkers[] = {" id=\"", "url(#", "href=\"#"};
  std::size_t at = 0;
  while (at < svg.size()) {
    std::size_t next = std::string_view::npos;
    std::string_view marker;
    for (std::string_view m : kMarkers)
      if (const std::size_t found = svg.find(m, at); found < next) {
        next = found;
        marker = m;
      }
    if (next == std::string_view::npos) {
      out += svg.substr(at);
      break;
    }
    out += svg.substr(at, next + marker.size() - at);
    out += prefix;
    at = next + marker.size();
  }
  return out;
}
}  // namespace

void HtmlReport::add_figure(std::string_view svg, std::string_view caption) {
  body_ += "<figure>\n";
  body_ += with_prefixed_ids(svg, "f" + std::to_string(figures_++) + "-");
  if (!caption.empty()) body_ += "<figcaption>" + xml_escape(caption) + "</figcaption>\n";
  body_ += "</figure>\n";
}

void HtmlReport::add_figure_row(std::span<const std::pair<std::string, std::string>> svgs_and_captions) {
  body_ += "<div class=\"row\">\n";
  for (const auto& [svg, caption] : svgs_and_captions) add_figure(svg, caption);
  body_ += "</div>\n";
}

void HtmlReport::add_table(const Table& table, std::string_view caption) {
  body_ += "<table>\n";
  if (!caption.empty()) body_ += "<caption>" + xml_escape(caption) + "</caption>\n";
  body_ += "<thead><tr>";
  for (const std::string& cell : table.header) body_ += "<th>" + xml_escape(cell) + "</th>";
  body_ += "</tr></thead>\n<tbody>\n";
  for (const auto& row : table.rows) {
    body_ += "<tr>";
    for (std::size_t i = 0; i < row.size(); ++i) {
      const bool numeric = i < table.numeric.size() && table.numeric[i];
      body_ += std::string(numeric ? "<td class=\"num\">" : "<td>") + xml_escape(row[i]) + "</td>";
    }
    body_ += "</tr>\n";
  }
  body_ += "</tbody>\n</table>\n";
}

void HtmlReport::add_facts(std::span<const std::pair<std::string, std::string>> facts) {
  body_ += "<dl class=\"facts\">\n";
  for (const auto& [key, value] : facts)
    body_ += "<dt>" + xml_escape(key) + "</dt><dd>" + xml_escape(value) + "</dd>\n";
  body_ += "</dl>\n";
}

void HtmlReport::add_html(std::string_view html) {
  body_ += html;
  body_ += "\n";
}

std::string HtmlReport::str() const {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         xml_escape(title_) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<h1>" +
         xml_escape(title_) + "</h1>\n" + body_ + "</body>\n</html>\n";
}

}  // namespace fuzzynav::report
