// SPDX-License-Identifier: GPL-3.0-or-later
// A small SVG writer: the building block of every plot and of the HTML report.
//
// Everything it writes is a valid standalone SVG 1.1 document: text and attribute values are
// XML-escaped, numbers are written without locale and never as `nan`/`inf`, and every element
// opened with `open` is closed by `str()` at the latest.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fuzzynav::report {

// Escapes text for XML character data and attribute values.
std::string xml_escape(std::string_view text);

// A number for an SVG attribute: up to 6 significant digits, "C" locale; a non-finite value
// (which no SVG attribute accepts) is written as 0.
std::string svg_number(double value);

// Attribute name/value pairs; values are escaped when written.
using SvgAttributes = std::vector<std::pair<std::string, std::string>>;

class SvgDocument {
 public:
  SvgDocument(double width, double height);

  void line(double x1, double y1, double x2, double y2, std::string_view stroke, double stroke_width = 1.0);
  void rect(double x, double y, double width, double height, std::string_view fill,
            std::string_view stroke = "none");
  // `points` is an SVG points list, "x1,y1 x2,y2 ...".
  void polyline(std::string_view points, std::string_view stroke, double stroke_width = 1.5);
  void text(double x, double y, std::string_view content, double size = 12.0,
            std::string_view anchor = "start");
  void raw(std::string_view element);  // an element written by the caller (already escaped)

  // Any element, with escaped attributes and optional escaped text content.
  void element(std::string_view name, const SvgAttributes& attributes, std::string_view content = {});
  // A container element (g, defs, clipPath, ...) left open until the matching close().
  void open(std::string_view name, const SvgAttributes& attributes = {});
  void close();
  // An id unique within this document ("<prefix><n>"), for clip paths and gradients.
  std::string unique_id(std::string_view prefix);
  // The document's <title> (shown by browsers as the tab name / tooltip).
  void set_title(std::string_view title);

  double width() const { return width_; }
  double height() const { return height_; }
  std::string str() const;  // the complete document (closing any element still open)

 private:
  double width_;
  double height_;
  std::string title_;
  std::string body_;
  std::vector<std::string> open_elements_;
  int next_id_ = 0;
};

}  // namespace fuzzynav::report
