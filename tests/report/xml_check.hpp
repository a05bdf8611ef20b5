// SPDX-License-Identifier: GPL-3.0-or-later
// A tiny XML well-formedness checker for tests of the SVG writers: tags nest and match,
// attributes are quoted and unique per element, text and attribute values hold no raw '<' and
// only the five predefined or numeric entity references, and there is exactly one root element.
// It counts elements by name so tests can assert on the structure. Not a validating parser
// (no DTDs, no namespaces check beyond the root's xmlns).
#pragma once

#include <cctype>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace fuzzynav::test {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;  // values with entities still escaped
  std::string text;                               // direct character data, escaped
};

struct XmlCheck {
  bool ok = false;
  std::string error;                  // the first problem, with its byte offset
  std::map<std::string, int> counts;  // elements by name
  std::vector<XmlElement> elements;   // every element, in document order
  std::string root;                   // the root element's name

  int count(const std::string& name) const {
    const auto it = counts.find(name);
    return it == counts.end() ? 0 : it->second;
  }
};

namespace detail {

inline bool name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ':';
}

// Checks that `s` has only valid references: &amp; &lt; &gt; &quot; &apos; &#N; &#xH;.
inline bool valid_references(std::string_view s, bool allow_lt) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && !allow_lt) return false;
    if (s[i] != '&') continue;
    const std::size_t end = s.find(';', i);
    if (end == std::string_view::npos) return false;
    const std::string_view ref = s.substr(i + 1, end - i - 1);
    static const std::set<std::string_view> named = {"amp", "lt", "gt", "quot", "apos"};
    bool good = named.count(ref) > 0;
    if (!good && ref.size() >= 2 && ref[0] == '#') {
      good = true;
      const bool hex = ref[1] == 'x';
      for (std::size_t k = hex ? 2 : 1; k < ref.size(); ++k)
        if (!(hex ? std::isxdigit(static_cast<unsigned char>(ref[k]))
                  : std::isdigit(static_cast<unsigned char>(ref[k]))))
          good = false;
      if (hex && ref.size() == 2) good = false;
    }
    if (!good) return false;
    i = end;
  }
  return true;
}

}  // namespace detail

inline XmlCheck check_xml(std::string_view doc) {
  XmlCheck result;
  std::vector<std::size_t> stack;  // indices into result.elements
  std::size_t i = 0;
  bool root_closed = false;
  const auto fail = [&](const std::string& message) {
    result.ok = false;
    result.error = "offset " + std::to_string(i) + ": " + message;
    return result;
  };
  const auto skip_space = [&] {
    while (i < doc.size() && std::isspace(static_cast<unsigned char>(doc[i]))) ++i;
  };
  while (i < doc.size()) {
    if (doc[i] != '<') {
      const std::size_t next = doc.find('<', i);
      const std::string_view text =
          doc.substr(i, next == std::string_view::npos ? std::string_view::npos : next - i);
      if (!detail::valid_references(text, false)) return fail("bad character data or entity reference");
      if (stack.empty()) {
        for (char c : text)
          if (!std::isspace(static_cast<unsigned char>(c))) return fail("text outside the root element");
      } else {
        result.elements[stack.back()].text += std::string(text);
      }
      if (next == std::string_view::npos) break;
      i = next;
      continue;
    }
    if (doc.substr(i, 4) == "<!--") {
      const std::size_t end = doc.find("-->", i + 4);
      if (end == std::string_view::npos) return fail("unterminated comment");
      i = end + 3;
      continue;
    }
    if (doc.substr(i, 2) == "<?") {
      const std::size_t end = doc.find("?>", i + 2);
      if (end == std::string_view::npos) return fail("unterminated processing instruction");
      i = end + 2;
      continue;
    }
    if (doc.substr(i, 2) == "</") {
      i += 2;
      const std::size_t start = i;
      while (i < doc.size() && detail::name_char(doc[i])) ++i;
      const std::string name(doc.substr(start, i - start));
      skip_space();
      if (i >= doc.size() || doc[i] != '>') return fail("malformed end tag </" + name);
      ++i;
      if (stack.empty() || result.elements[stack.back()].name != name)
        return fail("unmatched end tag </" + name + ">");
      stack.pop_back();
      if (stack.empty()) root_closed = true;
      continue;
    }
    // Start tag.
    ++i;
    const std::size_t start = i;
    while (i < doc.size() && detail::name_char(doc[i])) ++i;
    if (i == start) return fail("a '<' that starts no tag");
    if (root_closed) return fail("a second root element");
    XmlElement element;
    element.name = std::string(doc.substr(start, i - start));
    bool self_closing = false;
    while (true) {
      const std::size_t before = i;
      skip_space();
      if (i >= doc.size()) return fail("unterminated start tag <" + element.name);
      if (doc[i] == '>') {
        ++i;
        break;
      }
      if (doc.substr(i, 2) == "/>") {
        i += 2;
        self_closing = true;
        break;
      }
      if (i == before) return fail("attributes must be separated by white space in <" + element.name);
      const std::size_t name_start = i;
      while (i < doc.size() && detail::name_char(doc[i])) ++i;
      if (i == name_start) return fail("bad attribute name in <" + element.name);
      const std::string attribute(doc.substr(name_start, i - name_start));
      skip_space();
      if (i >= doc.size() || doc[i] != '=') return fail("attribute " + attribute + " without '='");
      ++i;
      skip_space();
      if (i >= doc.size() || (doc[i] != '"' && doc[i] != '\''))
        return fail("unquoted attribute " + attribute);
      const char quote = doc[i++];
      const std::size_t end = doc.find(quote, i);
      if (end == std::string_view::npos) return fail("unterminated attribute " + attribute);
      const std::string_view value = doc.substr(i, end - i);
      if (!detail::valid_references(value, false)) return fail("bad attribute value of " + attribute);
      if (!element.attributes.emplace(attribute, std::string(value)).second)
        return fail("duplicate attribute " + attribute + " in <" + element.name);
      i = end + 1;
    }
    ++result.counts[element.name];
    if (stack.empty() && result.root.empty()) result.root = element.name;
    result.elements.push_back(std::move(element));
    if (!self_closing) {
      stack.push_back(result.elements.size() - 1);
    } else if (stack.empty()) {
      root_closed = true;
    }
  }
  if (!stack.empty()) return fail("unclosed element <" + result.elements[stack.back()].name + ">");
  if (result.root.empty()) return fail("no root element");
  result.ok = true;
  return result;
}

}  // namespace fuzzynav::test
