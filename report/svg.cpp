// SPDX-License-Identifier: GPL-3.0-or-later
#include "report/svg.hpp"

#include <cmath>

#include "report/detail/number.hpp"

namespace fuzzynav::report {

std::string svg_number(double value) {
  if (!std::isfinite(value)) return "0";
  return detail::without_negative_zero(detail::significant_text(value, 6));
}

namespace {
// Length of the well-formed UTF-8 sequence starting at text[i], or 0 if it is malformed
// (overlong forms, surrogates and code points above U+10FFFF are malformed too).
std::size_t utf8_sequence_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  unsigned code_point = 0;
  if (lead < 0x80) return 1;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
    code_point = lead & 0x1Fu;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    code_point = lead & 0x0Fu;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    code_point = lead & 0x07u;
  } else
    return 0;
  if (i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0u) != 0x80u) return 0;
    code_point = (code_point << 6) | (byte(i + k) & 0x3Fu);
  }
  if ((length == 3 && (code_point < 0x800 || (code_point >= 0xD800 && code_point <= 0xDFFF))) ||
      (length == 4 && (code_point < 0x10000 || code_point > 0x10FFFF)))
    return 0;
  return length;
}
}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    const std::size_t length = utf8_sequence_length(text, i);
    if (length == 0) {  // not UTF-8: the replacement character keeps the document well-formed
      out += "\xEF\xBF\xBD";
      ++i;
      continue;
    }
    if (length > 1) {
      out.append(text.substr(i, length));
      i += length;
      continue;
    }
    ++i;
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters other than tab, newline and carriage return are not allowed in
        // XML 1.0 at all, not even escaped: drop them.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') break;
        out += c;
    }
  }
  return out;
}

SvgDocument::SvgDocument(double width, double height) : width_(width), height_(height) {}

void SvgDocument::line(double x1, double y1, double x2, double y2, std::string_view stroke,
                       double stroke_width) {
  body_ += "<line x1=\"" + svg_number(x1) + "\" y1=\"" + svg_number(y1) + "\" x2=\"" + svg_number(x2) +
           "\" y2=\"" + svg_number(y2) + "\" stroke=\"" + xml_escape(stroke) + "\" stroke-width=\"" +
           svg_number(stroke_width) + "\"/>\n";
}

void SvgDocument::rect(double x, double y, double width, double height, std::string_view fill,
                       std::string_view stroke) {
  body_ += "<rect x=\"" + svg_number(x) + "\" y=\"" + svg_number(y) + "\" width=\"" + svg_number(width) +
           "\" height=\"" + svg_number(height) + "\" fill=\"" + xml_escape(fill) + "\" stroke=\"" +
           xml_escape(stroke) + "\"/>\n";
}

void SvgDocument::polyline(std::string_view points, std::string_view stroke, double stroke_width) {
  body_ += "<polyline fill=\"none\" stroke=\"" + xml_escape(stroke) + "\" stroke-width=\"" +
           svg_number(stroke_width) + "\" points=\"" + xml_escape(points) + "\"/>\n";
}

void SvgDocument::text(double x, double y, std::string_view content, double size, std::string_view anchor) {
  body_ += "<text x=\"" + svg_number(x) + "\" y=\"" + svg_number(y) + "\" font-size=\"" + svg_number(size) +
           "\" text-anchor=\"" + xml_escape(anchor) + "\">" + xml_escape(content) + "</text>\n";
}

void SvgDocument::raw(std::string_view element) {
  body_ += element;
  body_ += '\n';
}

namespace {
std::string start_tag(std::string_view name, const SvgAttributes& attributes) {
  std::string out = "<" + std::string(name);
  for (const auto& [key, value] : attributes) out += " " + key + "=\"" + xml_escape(value) + "\"";
  return out;
}
}  // namespace

void SvgDocument::element(std::string_view name, const SvgAttributes& attributes, std::string_view content) {
  body_ += start_tag(name, attributes);
  if (content.empty()) {
    body_ += "/>\n";
  } else {
    body_ += ">" + xml_escape(content) + "</" + std::string(name) + ">\n";
  }
}

void SvgDocument::open(std::string_view name, const SvgAttributes& attributes) {
  body_ += start_tag(name, attributes) + ">\n";
  open_elements_.emplace_back(name);
}

void SvgDocument::close() {
  if (open_elements_.empty()) return;
  body_ += "</" + open_elements_.back() + ">\n";
  open_elements_.pop_back();
}

std::string SvgDocument::unique_id(std::string_view prefix) {
  return std::string(prefix) + std::to_string(next_id_++);
}

void SvgDocument::set_title(std::string_view title) { title_ = title; }

std::string SvgDocument::str() const {
  std::string out = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + svg_number(width_) +
                    "\" height=\"" + svg_number(height_) + "\" viewBox=\"0 0 " + svg_number(width_) + " " +
                    svg_number(height_) + "\" font-family=\"sans-serif\">\n";
  if (!title_.empty()) out += "<title>" + xml_escape(title_) + "</title>\n";
  out += body_;
  for (auto it = open_elements_.rbegin(); it != open_elements_.rend(); ++it) out += "</" + *it + ">\n";
  out += "</svg>\n";
  return out;
}

}  // namespace fuzzynav::report
