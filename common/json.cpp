// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/json.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "common/detail/json.hpp"

namespace fuzzynav::common {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::size_t skip_blanks(std::string_view text, std::size_t at) {
  while (at < text.size() && is_blank(text[at])) ++at;
  return at;
}

// One past the closing quote of the string whose opening quote is at `at` (or the end).
std::size_t end_of_string(std::string_view text, std::size_t at) {
  ++at;
  while (at < text.size() && text[at] != '"') at += text[at] == '\\' ? 2 : 1;
  return std::min(at + 1, text.size());
}

// One past a number, true, false or null starting at `at`.
std::size_t end_of_scalar(std::string_view text, std::size_t at) {
  while (at < text.size() && !is_blank(text[at]) && text[at] != ',' && text[at] != '}' && text[at] != ']' &&
         text[at] != ':')
    ++at;
  return at;
}

void append_utf8(std::string& out, unsigned code) {
  if (code < 0x80) {
    out += static_cast<char>(code);
  } else if (code < 0x800) {
    out += static_cast<char>(0xC0 | (code >> 6));
    out += static_cast<char>(0x80 | (code & 0x3F));
  } else if (code < 0x10000) {
    out += static_cast<char>(0xE0 | (code >> 12));
    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (code & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (code >> 18));
    out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (code & 0x3F));
  }
}

unsigned hex4(std::string_view raw, std::size_t at) {
  unsigned code = 0;
  if (at + 4 > raw.size()) return 0xFFFD;
  std::from_chars(raw.data() + at, raw.data() + at + 4, code, 16);
  return code;
}

// The decoded content of a string token's inside (between the quotes).
std::string decode_string(std::string_view raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] != '\\' || i + 1 >= raw.size()) {
      out += raw[i];
      continue;
    }
    const char e = raw[++i];
    switch (e) {
      case 'b':
        out += '\b';
        break;
      case 'f':
        out += '\f';
        break;
      case 'n':
        out += '\n';
        break;
      case 'r':
        out += '\r';
        break;
      case 't':
        out += '\t';
        break;
      case 'u': {
        unsigned code = hex4(raw, i + 1);
        i += 4;
        if (code >= 0xD800 && code < 0xDC00 && i + 2 < raw.size() && raw[i + 1] == '\\' &&
            raw[i + 2] == 'u') {
          const unsigned low = hex4(raw, i + 3);
          if (low >= 0xDC00 && low < 0xE000) {
            code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
            i += 6;
          }
        }
        append_utf8(out, code);
        break;
      }
      default:
        out += e;  // " \ /
    }
  }
  return out;
}

// The tokens of a JSON pointer, unescaped; nullopt when it is not one ("" -> no tokens).
std::optional<std::vector<std::string>> split_pointer(std::string_view pointer) {
  std::vector<std::string> tokens;
  if (pointer.empty()) return tokens;
  if (pointer.front() != '/') return std::nullopt;
  std::size_t at = 1;
  while (true) {
    const std::size_t slash = pointer.find('/', at);
    const std::string_view raw = pointer.substr(at, slash == std::string_view::npos ? slash : slash - at);
    std::string token;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '~' && i + 1 < raw.size() && (raw[i + 1] == '0' || raw[i + 1] == '1')) {
        token += raw[i + 1] == '1' ? '/' : '~';
        ++i;
      } else {
        token += raw[i];
      }
    }
    tokens.push_back(std::move(token));
    if (slash == std::string_view::npos) break;
    at = slash + 1;
  }
  return tokens;
}

std::optional<std::size_t> array_index(const std::string& token) {
  if (token.empty() || token.size() > 10) return std::nullopt;
  std::size_t index = 0;
  for (char c : token) {
    if (c < '0' || c > '9') return std::nullopt;
    index = index * 10 + static_cast<std::size_t>(c - '0');
  }
  return index;
}

}  // namespace

std::optional<std::size_t> find_excess_nesting(std::string_view text, int max_depth) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::nullopt;
}

std::optional<Diagnostic> check_json_nesting(std::string_view text, const std::string& file, int max_depth) {
  const auto deep = find_excess_nesting(text, max_depth);
  if (!deep) return std::nullopt;
  return diagnostic_at(text, file, *deep,
                       "JSON nested deeper than " + std::to_string(max_depth) + " levels (the limit)");
}

std::string json_pointer_token(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string json_pointer_join(std::string_view pointer, std::string_view key) {
  return std::string(pointer) + "/" + json_pointer_token(key);
}
std::string json_pointer_join(std::string_view pointer, std::size_t index) {
  return std::string(pointer) + "/" + std::to_string(index);
}

// ---- JsonIndex ---------------------------------------------------------------------------------

JsonIndex::JsonIndex(std::string_view text) : text_(text) {
  if (text.size() >= kNone) return;  // offsets are 32-bit; every reader's limit is far below
  struct Open {
    std::uint32_t node;
    std::vector<std::uint32_t> children;
    std::uint32_t key_offset = kNone, key_length = 0;  // of the member being read (objects)
  };
  std::vector<Open> stack;
  const auto add = [&](std::size_t offset, Kind kind) {
    Node node;
    node.offset = static_cast<std::uint32_t>(offset);
    node.kind = kind;
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    if (!stack.empty()) {
      Open& parent = stack.back();
      node.parent = parent.node;
      node.key_offset = parent.key_offset;
      node.key_length = parent.key_length;
      parent.children.push_back(index);
    }
    nodes_.push_back(node);
    return index;
  };
  const auto close = [&] {
    Open& open = stack.back();
    Node& node = nodes_[open.node];
    node.first_child = static_cast<std::uint32_t>(children_.size());
    node.child_count = static_cast<std::uint32_t>(open.children.size());
    children_.insert(children_.end(), open.children.begin(), open.children.end());
    stack.pop_back();
  };
  // Reads `"name" :` of an object member at `at`; false on malformed text.
  const auto member_name = [&](std::size_t& at) {
    if (at >= text.size() || text[at] != '"') return false;
    const std::size_t end = end_of_string(text, at);
    stack.back().key_offset = static_cast<std::uint32_t>(at);
    stack.back().key_length = static_cast<std::uint32_t>(end - at);
    at = skip_blanks(text, end);
    if (at >= text.size() || text[at] != ':') return false;
    at = skip_blanks(text, at + 1);
    return true;
  };

  std::size_t at = skip_blanks(text, 0);
  bool want_value = true;
  while (at < text.size()) {
    if (want_value) {
      const char c = text[at];
      if (c == '{' || c == '[') {
        stack.push_back({add(at, c == '{' ? Kind::Object : Kind::Array), {}});
        at = skip_blanks(text, at + 1);
        if (at < text.size() && text[at] == (c == '{' ? '}' : ']')) {
          close();
          ++at;
          want_value = false;
        } else if (c == '{' && !member_name(at)) {
          break;
        }
        continue;
      }
      add(at, Kind::Scalar);
      at = c == '"' ? end_of_string(text, at) : end_of_scalar(text, at);
      if (at == nodes_.back().offset) break;  // not a value at all: malformed
      want_value = false;
      continue;
    }
    at = skip_blanks(text, at);
    if (stack.empty() || at >= text.size()) break;  // the document is complete (or cut short)
    const char c = text[at];
    const bool object = nodes_[stack.back().node].kind == Kind::Object;
    if (c == ',') {
      at = skip_blanks(text, at + 1);
      if (object && !member_name(at)) break;
      want_value = true;
    } else if (c == (object ? '}' : ']')) {
      close();
      ++at;
    } else {
      break;
    }
  }
  while (!stack.empty()) close();  // malformed text: keep what was read
}

bool JsonIndex::key_equals(const Node& node, std::string_view key) const {
  if (node.key_offset == kNone || node.key_length < 2) return false;
  const std::string_view raw = text_.substr(node.key_offset + 1, node.key_length - 2);
  if (raw.find('\\') == std::string_view::npos) return raw == key;
  return decode_string(raw) == key;
}

std::string JsonIndex::key_of(const Node& node) const {
  if (node.key_offset == kNone || node.key_length < 2) return {};
  return decode_string(text_.substr(node.key_offset + 1, node.key_length - 2));
}

std::optional<std::uint32_t> JsonIndex::find(std::string_view pointer) const {
  if (nodes_.empty()) return std::nullopt;
  const auto tokens = split_pointer(pointer);
  if (!tokens) return std::nullopt;
  std::uint32_t at = 0;
  for (const std::string& token : *tokens) {
    const Node& node = nodes_[at];
    if (node.kind == Kind::Object) {
      std::optional<std::uint32_t> found;
      for (std::uint32_t k = 0; k < node.child_count; ++k) {
        const std::uint32_t child = children_[node.first_child + k];
        if (key_equals(nodes_[child], token)) found = child;  // the last of repeated names
      }
      if (!found) return std::nullopt;
      at = *found;
    } else if (node.kind == Kind::Array) {
      const auto index = array_index(token);
      if (!index || *index >= node.child_count) return std::nullopt;
      at = children_[node.first_child + *index];
    } else {
      return std::nullopt;
    }
  }
  return at;
}

std::optional<std::size_t> JsonIndex::value_offset(std::string_view pointer) const {
  const auto node = find(pointer);
  if (!node) return std::nullopt;
  return nodes_[*node].offset;
}

std::optional<std::size_t> JsonIndex::key_offset(std::string_view pointer) const {
  const auto node = find(pointer);
  if (!node || nodes_[*node].key_offset == kNone) return std::nullopt;
  return nodes_[*node].key_offset;
}

std::size_t JsonIndex::nearest_offset(std::string_view pointer, bool member_name) const {
  if (member_name)
    if (const auto key = key_offset(pointer)) return *key;
  std::string_view prefix = pointer;
  while (true) {
    if (const auto value = value_offset(prefix)) return *value;
    const std::size_t slash = prefix.rfind('/');
    if (prefix.empty() || slash == std::string_view::npos) return 0;
    prefix = prefix.substr(0, slash);
  }
}

std::string JsonIndex::pointer_of(std::uint32_t node) const {
  std::vector<std::string> tokens;
  while (nodes_[node].parent != kNone) {
    const Node& parent = nodes_[nodes_[node].parent];
    if (parent.kind == Kind::Object) {
      tokens.push_back(json_pointer_token(key_of(nodes_[node])));
    } else {
      std::uint32_t k = 0;
      while (k < parent.child_count && children_[parent.first_child + k] != node) ++k;
      tokens.push_back(std::to_string(k));
    }
    node = nodes_[node].parent;
  }
  std::string out;
  for (auto it = tokens.rbegin(); it != tokens.rend(); ++it) out += "/" + *it;
  return out;
}

std::vector<std::pair<std::string, std::size_t>> JsonIndex::duplicate_keys() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> repeated;  // (key offset, node)
  for (const Node& node : nodes_) {
    if (node.kind != Kind::Object || node.child_count < 2) continue;
    std::vector<std::pair<std::string, std::uint32_t>> names;  // (name, child), document order
    for (std::uint32_t k = 0; k < node.child_count; ++k) {
      const std::uint32_t child = children_[node.first_child + k];
      names.emplace_back(key_of(nodes_[child]), child);
    }
    std::stable_sort(names.begin(), names.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t k = 1; k < names.size(); ++k)
      if (names[k].first == names[k - 1].first)
        repeated.emplace_back(nodes_[names[k].second].key_offset, names[k].second);
    if (repeated.size() >= kMaxDuplicates) break;
  }
  std::sort(repeated.begin(), repeated.end());
  if (repeated.size() > kMaxDuplicates) repeated.resize(kMaxDuplicates);
  std::vector<std::pair<std::string, std::size_t>> out;
  for (const auto& [offset, node] : repeated) out.emplace_back(pointer_of(node), offset);
  return out;
}

// ---- parsing (common/detail/json.hpp) -----------------------------------------------------------

namespace detail {

std::optional<std::size_t> find_overflowing_number(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '"') {
      i = end_of_string(text, i);
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      const std::size_t end = end_of_scalar(text, i);
      const std::string token(text.substr(i, end - i));
      const double value = std::strtod(token.c_str(), nullptr);  // the C locale: '.' decimals
      if (std::isinf(value)) return i;
      i = std::max(end, i + 1);
    } else {
      ++i;
    }
  }
  return std::nullopt;
}

Diagnostic json_exception_diagnostic(std::string_view text, const std::string& file,
                                     const nlohmann::json::exception& exception) {
  // nlohmann's message without its "[json.exception.parse_error.101] parse error at line L,
  // column C: " prefix: the diagnostic carries the position itself.
  std::string message = exception.what();
  if (const std::size_t bracket = message.find("] "); bracket != std::string::npos)
    message = message.substr(bracket + 2);
  if (message.rfind("parse error", 0) == 0)
    if (const std::size_t colon = message.find(": "); colon != std::string::npos)
      message = message.substr(colon + 2);
  if (const auto* parse_error = dynamic_cast<const nlohmann::json::parse_error*>(&exception)) {
    // `byte` is 1-based: the position of the character that could not be read.
    const std::size_t offset =
        parse_error->byte == 0 ? 0 : std::min<std::size_t>(parse_error->byte - 1, text.size());
    return diagnostic_at(text, file, offset, "invalid JSON: " + message);
  }
  // out_of_range.406, a number beyond a double ("1e400"): nlohmann gives no position.
  const std::size_t offset = find_overflowing_number(text).value_or(0);
  return diagnostic_at(text, file, offset, "invalid JSON: " + message + " (beyond the range of a double)");
}

std::optional<Diagnostic> duplicate_key_diagnostic(std::string_view text, const std::string& file) {
  const JsonIndex index(text);
  const auto duplicates = index.duplicate_keys();
  if (duplicates.empty()) return std::nullopt;
  const auto& [pointer, offset] = duplicates.front();
  std::string message = "duplicate key";
  const std::size_t slash = pointer.rfind('/');
  if (slash != std::string::npos) {
    std::string name = pointer.substr(slash + 1);  // unescape RFC 6901: ~1 -> /, ~0 -> ~
    for (std::size_t at = 0; (at = name.find("~1", at)) != std::string::npos; ++at) name.replace(at, 2, "/");
    for (std::size_t at = 0; (at = name.find("~0", at)) != std::string::npos; ++at) name.replace(at, 2, "~");
    message += " \"" + name + "\"";
  }
  message += " (a JSON object names each key once)";
  return diagnostic_at(text, file, offset, std::move(message), pointer);
}

}  // namespace detail
}  // namespace fuzzynav::common
