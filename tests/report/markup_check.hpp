// SPDX-License-Identifier: GPL-3.0-or-later
// A small well-formedness check for the SVG and HTML this project writes: every element closed
// in order (HTML void elements aside), attributes quoted, every '&' an entity. Returns an
// empty string when well formed, else what is wrong and where.
#pragma once

#include <algorithm>
#include <cctype>
#include <string>
#include <string_view>
#include <vector>

namespace fuzzynav::test {

inline std::string markup_problem(std::string_view text) {
  std::vector<std::string> open;
  auto where = [&](std::size_t at) { return " at byte " + std::to_string(at); };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '&') {
      std::size_t j = i + 1;
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '#')) ++j;
      if (j == i + 1 || j >= text.size() || text[j] != ';') return "bare '&'" + where(i);
      continue;
    }
    if (c == '>') return "stray '>'" + where(i);
    if (c != '<') continue;
    if (text.substr(i, 2) == "<!" || text.substr(i, 2) == "<?") {
      const std::size_t end = text.find('>', i);
      if (end == std::string_view::npos) return "unclosed declaration" + where(i);
      i = end;
      continue;
    }
    // A tag: scan to its '>' outside quoted attribute values.
    std::size_t j = i + 1;
    char quote = 0;
    for (; j < text.size(); ++j) {
      if (quote) {
        if (text[j] == quote)
          quote = 0;
        else if (text[j] == '<')
          return "'<' inside an attribute" + where(j);
      } else if (text[j] == '"' || text[j] == '\'') {
        quote = text[j];
      } else if (text[j] == '>') {
        break;
      } else if (text[j] == '<') {
        return "'<' inside a tag" + where(j);
      }
    }
    if (j >= text.size()) return "unclosed tag" + where(i);
    std::string_view tag = text.substr(i + 1, j - i - 1);
    const bool closing = !tag.empty() && tag.front() == '/';
    const bool self_closing = !tag.empty() && tag.back() == '/';
    if (closing) tag.remove_prefix(1);
    std::size_t name_end = 0;
    while (name_end < tag.size() && !std::isspace(static_cast<unsigned char>(tag[name_end])) &&
           tag[name_end] != '/')
      ++name_end;
    const std::string name(tag.substr(0, name_end));
    if (name.empty()) return "tag without a name" + where(i);
    // Attributes: name="value" pairs only.
    std::string_view rest = tag.substr(name_end);
    if (!closing) {
      std::size_t k = 0;
      while (k < rest.size()) {
        while (k < rest.size() && (std::isspace(static_cast<unsigned char>(rest[k])) || rest[k] == '/')) ++k;
        if (k >= rest.size()) break;
        while (k < rest.size() && rest[k] != '=' && !std::isspace(static_cast<unsigned char>(rest[k]))) ++k;
        if (k >= rest.size() || rest[k] != '=')
          return "attribute without a value in <" + name + ">" + where(i);
        ++k;
        if (k >= rest.size() || (rest[k] != '"' && rest[k] != '\''))
          return "unquoted attribute in <" + name + ">" + where(i);
        const char q = rest[k];
        const std::size_t end = rest.find(q, k + 1);
        if (end == std::string_view::npos) return "unterminated attribute in <" + name + ">" + where(i);
        k = end + 1;
      }
    }
    static const std::vector<std::string> kVoid{"meta", "br", "hr", "img", "input", "link"};
    const bool is_void = std::find(kVoid.begin(), kVoid.end(), name) != kVoid.end();
    if (closing) {
      if (open.empty() || open.back() != name)
        return "</" + name + "> closes <" + (open.empty() ? std::string("nothing") : open.back()) + ">" +
               where(i);
      open.pop_back();
    } else if (!self_closing && !is_void) {
      open.push_back(name);
    }
    i = j;
  }
  if (!open.empty()) return "<" + open.back() + "> never closed";
  return {};
}

}  // namespace fuzzynav::test
